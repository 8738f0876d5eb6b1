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
        " $(dirname {output}) > {log} 2>&1"


rule run_sph:
    """SPH propagation for one rheology (skipped, and said so, when the scene did not fail)."""
    input:
        "results/{scene}/runout/transition.json",
    output:
        "results/{scene}/runout/sph_{rheology}/metrics.json",
    log:
        "logs/{scene}/sph_{rheology}.log",
    benchmark:
        "benchmarks/{scene}/run_sph_{rheology}.tsv"
    shell:
        "{PY} -m scripts.run_sph {input} {wildcards.rheology} $(dirname {output}) > {log} 2>&1"
