rule prepare_runout:
    """Transition: the failed mass as SPH particles with S and eq. 16 density; post-failure terrain."""
    input:
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
    output:
        "results/{scene}/runout/transition.json",
    log:
        "logs/{scene}/transition.log",
    benchmark:
        "benchmarks/{scene}/prepare_runout.tsv"
    shell:
        "{PY} -m scripts.transition {input.scene} $(dirname {input.failure})"
        " $(dirname {output}) > {log} 2>&1" + STAGE_LINE


rule run_sph:
    """SPH propagation for one rheology (skipped, and said so, when the scene did not fail)."""
    input:
        "results/{scene}/runout/transition.json",
    output:
        "results/{scene}/runout/sph_{rheology}/metrics.json",
    log:
        "logs/{scene}/sph_{rheology}.log",
    # OpenMP, OMP_NUM_THREADS=2 (tools.env)
    threads: 2
    benchmark:
        "benchmarks/{scene}/run_sph_{rheology}.tsv"
    shell:
        "{PY} -m scripts.run_sph {input} {wildcards.rheology} $(dirname {output}) > {log} 2>&1" + STAGE_LINE


rule run_interfoam:
    """interFoam cross-check for one rheology (skipped, and said so, when the scene did not fail)."""
    input:
        transition="results/{scene}/runout/transition.json",
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
    output:
        "results/{scene}/runout/foam_{rheology}/metrics.json",
    log:
        "logs/{scene}/interfoam_{rheology}.log",
    benchmark:
        "benchmarks/{scene}/run_interfoam_{rheology}.tsv"
    shell:
        "{PY} -m scripts.run_interfoam {input.transition} {wildcards.rheology} $(dirname {output})"
        " {input.scene} {input.failure} > {log} 2>&1" + STAGE_LINE


rule compare_runout:
    """SPH against interFoam for every rheology: runout, kinetic energy, deposit (report)."""
    input:
        sph=lambda w: [f"results/{w.scene}/runout/sph_{law}/metrics.json"
                       for law in SCENES[w.scene]["runout"]["rheologies"]],
        foam=lambda w: [f"results/{w.scene}/runout/foam_{law}/metrics.json"
                        for law in SCENES[w.scene]["runout"]["rheologies"]],
    output:
        "results/{scene}/report/runout_comparison.json",
    log:
        "logs/{scene}/compare_runout.log",
    shell:
        "{PY} -m scripts.compare_runout results/{wildcards.scene}/runout"
        " $(dirname {output}) > {log} 2>&1" + STAGE_LINE
