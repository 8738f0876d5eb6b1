rule prepare_runout:
    """Transition: the failed mass as SPH particles with S and eq. 16 density; post-failure terrain."""
    input:
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
        # the failed triangles with S at failure (failure.json names them: ssr/<t>/failed_mass.vtu)
        ssr="results/{scene}/stability/ssr",
    output:
        transition="results/{scene}/runout/transition.json",
        # particles.csv, terrain.csv, case_<rheology>.json (empty when the scene did not fail)
        cases=directory("results/{scene}/runout/transition"),
    log:
        "logs/{scene}/prepare_runout.log",
    benchmark:
        "benchmarks/{scene}/prepare_runout.tsv"
    shell:
        "{PY} -m slidechain prepare_runout {input.scene} $(dirname {input.failure})"
        " $(dirname {output.transition}) > {log} 2>&1" + STAGE_LINE


rule run_sph:
    """SPH propagation for one rheology (skipped, and said so, when the scene did not fail).
    The folder holds metrics.json, series.csv, deposit.csv, case.json, terrain.csv, sph.log,
    frames/ and frames.pvd."""
    input:
        transition="results/{scene}/runout/transition.json",
        cases="results/{scene}/runout/transition",
    output:
        directory("results/{scene}/runout/sph_{rheology}"),
    log:
        "logs/{scene}/run_sph_{rheology}.log",
    # OpenMP, OMP_NUM_THREADS=2 (tools.env)
    threads: 2
    benchmark:
        "benchmarks/{scene}/run_sph_{rheology}.tsv"
    shell:
        "{PY} -m slidechain run_sph {input.transition} {wildcards.rheology} {output} > {log} 2>&1" + STAGE_LINE


rule run_interfoam:
    """interFoam cross-check for one rheology (skipped, and said so, when the scene did not fail).
    The folder holds metrics.json, series.csv, deposit.csv and the OpenFOAM case (case/)."""
    input:
        transition="results/{scene}/runout/transition.json",
        cases="results/{scene}/runout/transition",
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
    output:
        directory("results/{scene}/runout/foam_{rheology}"),
    log:
        "logs/{scene}/run_interfoam_{rheology}.log",
    benchmark:
        "benchmarks/{scene}/run_interfoam_{rheology}.tsv"
    shell:
        "{PY} -m slidechain run_interfoam {input.transition} {wildcards.rheology} {output}"
        " {input.scene} {input.failure} > {log} 2>&1" + STAGE_LINE


def runout_folders(wildcards, solver):
    """The run folders of every rheology of the scene: solver "sph" or "foam"."""
    return [f"results/{wildcards.scene}/runout/{solver}_{law}"
            for law in SCENES[wildcards.scene]["runout"]["rheologies"]]


rule compare_runout:
    """SPH against interFoam for every rheology: runout, kinetic energy, deposit (report)."""
    input:
        transition="results/{scene}/runout/transition.json",
        sph=lambda w: runout_folders(w, "sph"),
        foam=lambda w: runout_folders(w, "foam"),
    output:
        json="results/{scene}/report/runout_comparison.json",
        png=report("results/{scene}/report/runout_comparison.png",
                   caption="../report/runout_comparison.rst", category="Runout"),
    log:
        "logs/{scene}/compare_runout.log",
    benchmark:
        "benchmarks/{scene}/compare_runout.tsv"
    shell:
        "{PY} -m slidechain compare_runout $(dirname {input.transition})"
        " $(dirname {output.json}) > {log} 2>&1" + STAGE_LINE
