rule solve_ssr_dry:
    """Strength reduction of a dry scene (no infiltration stage): one F_S, Bishop beside it."""
    input:
        scene="results/{scene}/scene.json",
        msh="results/{scene}/mesh/mesh.msh",
        tags="results/{scene}/mesh/tags.json",
    output:
        # summary.json, curve.csv, ssr.in, ssr.log and, when a trial failed, mechanism.vtu
        directory("results/{scene}/stability/dry"),
    log:
        "logs/{scene}/solve_ssr_dry.log",
    benchmark:
        "benchmarks/{scene}/solve_ssr_dry.tsv"
    shell:
        "{PY} -m slidechain solve_ssr_dry {input.scene} $(dirname {input.msh})"
        " {output} > {log} 2>&1" + STAGE_LINE


rule solve_ssr:
    """F_S(t) from the infiltration snapshots: coarse scan, bisection in time, failure time."""
    input:
        scene="results/{scene}/scene.json",
        msh="results/{scene}/mesh/mesh.msh",
        tags="results/{scene}/mesh/tags.json",
        infiltration="results/{scene}/infiltration/summary.json",
        fields="results/{scene}/infiltration/fields.json",
        field_files="results/{scene}/infiltration/fields",
    output:
        fs="results/{scene}/stability/fs_vs_time.csv",
        schedule="results/{scene}/stability/schedule.json",
        failure="results/{scene}/stability/failure.json",
        # ssr/<t>/ per analysed time (curve, summary, mechanism, log; failed_mass.vtu at failure);
        # stability/.ssr_done/ is the resume cache of an interrupted run, not an output
        ssr=directory("results/{scene}/stability/ssr"),
    log:
        "logs/{scene}/solve_ssr.log",
    # two SSR processes at a time (slidechain/stability/fs_time.WORKERS)
    threads: 2
    benchmark:
        "benchmarks/{scene}/solve_ssr.tsv"
    shell:
        "{PY} -m slidechain solve_ssr {input.scene} $(dirname {input.msh})"
        " $(dirname {input.infiltration}) $(dirname {output.fs}) > {log} 2>&1" + STAGE_LINE


rule plot_stability:
    """F_S against time with the published failure times."""
    input:
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
        fs_csv="results/{scene}/stability/fs_vs_time.csv",
    output:
        fs=report("results/{scene}/report/fs_vs_time.png", caption="../report/fs_vs_time.rst",
                  category="Stability"),
        compare="results/{scene}/report/stability.json",
    log:
        "logs/{scene}/plot_stability.log",
    benchmark:
        "benchmarks/{scene}/plot_stability.tsv"
    shell:
        "{PY} -m slidechain plot_stability {input.scene} $(dirname {input.failure})"
        " $(dirname {output.fs}) > {log} 2>&1"
