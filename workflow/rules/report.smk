# The run as a user reads it: the slip surface at the F_S minimum, the SPH runout figures and
# one summary page per scene (slidechain/report/summary.py). Figures are declared with report() so that
# `snakemake --report FILE.html` gathers them with their captions (workflow/report/*.rst).


from slidechain.report.summary import VERIFICATION_FILES  # noqa: E402  (the stored SPH verification the report quotes)


def scene_source(wildcards):
    """The scene's YAML file (the report quotes its `# CHOICE` comments)."""
    if wildcards.scene == SCENE or wildcards.scene in SWEEP:
        return SCENE_FILE
    for path in sc.scene_files(Path(workflow.basedir) / "config"):
        if sc.load_scene(path)["scene"]["name"] == wildcards.scene:
            return str(path)
    raise ValueError(f"scene {wildcards.scene!r}: no scene file names it")


def chain_rules(scene):
    """The rules (benchmark file stems) of a scene's chain, report excluded."""
    st, ro = SCENES[scene]["stages"], SCENES[scene]["runout"]
    rules = ["mesh_slope", "plot_mesh"]
    if st["infiltration"]:
        rules += ["solve_richards", "plot_infiltration"]
    if st["stability"] and st["infiltration"]:
        rules += ["solve_ssr", "plot_stability", "plot_slip_surface"]
        if st["runout"]:
            rules += ["prepare_runout", "plot_runout"] + [f"run_sph_{law}" for law in ro["rheologies"]]
            if ro["interfoam"]:
                rules += ["compare_runout"] + [f"run_interfoam_{law}" for law in ro["rheologies"]]
    elif st["stability"]:
        rules += ["solve_ssr_dry"]
    return rules


def report_inputs(wildcards):
    """What the summary of a scene reads: the files of the stages the scene turns on, and the
    benchmark file of every rule of its chain (the wall time per stage)."""
    s, st = wildcards.scene, SCENES[wildcards.scene]["stages"]
    out = {"scene": f"results/{s}/scene.json", "source": scene_source(wildcards),
           "mesh": f"results/{s}/report/mesh.png",
           "bench": [f"benchmarks/{s}/{r}.tsv" for r in chain_rules(s)]}
    if st["infiltration"]:
        out.update(infiltration=f"results/{s}/infiltration/summary.json",
                   theta=f"results/{s}/report/theta_contours.png",
                   pore=f"results/{s}/report/pore_pressure.png",
                   sensors=f"results/{s}/report/sensors.png",
                   measured=f"results/{s}/report/measured_vs_model.json")
    if st["stability"] and st["infiltration"]:
        out.update(failure=f"results/{s}/stability/failure.json",
                   schedule=f"results/{s}/stability/schedule.json",
                   fs_csv=f"results/{s}/stability/fs_vs_time.csv",
                   fs=f"results/{s}/report/fs_vs_time.png",
                   slip=f"results/{s}/report/slip_surface.png")
        if st["runout"]:
            out["transition"] = f"results/{s}/runout/transition.json"
            out["cases"] = f"results/{s}/runout/transition"
            out["sph"] = runout_folders(wildcards, "sph")
            out["runout_figures"] = [f"results/{s}/report/{n}" for n in
                                     ("runout_snapshots.png", "runout_deposit.png", "runout_series.png")]
            # the SPH solver's stored granular verification, quoted beside the runout
            out["verification"] = [f"benchmarks/results/{n}" for n in VERIFICATION_FILES]
            if SCENES[s]["runout"]["interfoam"]:
                out["foam"] = runout_folders(wildcards, "foam")
                out["comparison"] = f"results/{s}/report/runout_comparison.json"
                out["comparison_figure"] = f"results/{s}/report/runout_comparison.png"
    elif st["stability"]:
        out["dry"] = f"results/{s}/stability/dry"
    return out


rule plot_slip_surface:
    """The SSR mechanism and Bishop's circle at the F_S minimum, failing or not."""
    input:
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
        fs_csv="results/{scene}/stability/fs_vs_time.csv",
        ssr="results/{scene}/stability/ssr",
    output:
        report("results/{scene}/report/slip_surface.png", caption="../report/slip_surface.rst",
               category="Stability"),
    log:
        "logs/{scene}/plot_slip_surface.log",
    benchmark:
        "benchmarks/{scene}/plot_slip_surface.tsv"
    shell:
        "{PY} -m slidechain plot_slip_surface {input.scene} $(dirname {input.failure}) {output} > {log} 2>&1"


rule plot_runout:
    """SPH snapshots coloured by speed, initial mass beside each deposit, KE/front/speed(t)."""
    input:
        scene="results/{scene}/scene.json",
        failure="results/{scene}/stability/failure.json",
        transition="results/{scene}/runout/transition.json",
        cases="results/{scene}/runout/transition",
        sph=lambda w: runout_folders(w, "sph"),
    output:
        snapshots=report("results/{scene}/report/runout_snapshots.png",
                         caption="../report/runout_snapshots.rst", category="Runout"),
        deposit=report("results/{scene}/report/runout_deposit.png",
                       caption="../report/runout_deposit.rst", category="Runout"),
        series=report("results/{scene}/report/runout_series.png",
                      caption="../report/runout_series.rst", category="Runout"),
    log:
        "logs/{scene}/plot_runout.log",
    benchmark:
        "benchmarks/{scene}/plot_runout.tsv"
    shell:
        "{PY} -m slidechain plot_runout {input.scene} $(dirname {input.failure})"
        " $(dirname {input.transition}) $(dirname {output.series}) > {log} 2>&1"


rule write_report:
    """One page per scene: summary.md (its first table is what `make run` prints), a
    self-contained summary.html and summary.json (slidechain/report/summary.py)."""
    input:
        unpack(report_inputs),
    output:
        md=report("results/{scene}/report/summary.md", caption="../report/summary.rst",
                  category="Summary"),
        html="results/{scene}/report/summary.html",
        json="results/{scene}/report/summary.json",
    log:
        "logs/{scene}/write_report.log",
    benchmark:
        "benchmarks/{scene}/write_report.tsv"
    shell:
        "{PY} -m slidechain write_report {input.scene} {input.source:q} results/{wildcards.scene}"
        " $(dirname {output.md}) {input.bench} > {log} 2>&1" + STAGE_LINE
