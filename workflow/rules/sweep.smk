# A parameter sweep over the scene (scene key `sweep`, slidechain/core/scene.py: expand_sweep): every
# variant runs its own chain; this rule gathers their reports.


def sweep_targets(scene, sweep, scenes):
    """The chains of every variant and the sweep report (instead of the base scene's chain)."""
    out = [f"results/{scene}/sweep/sweep.json", f"results/{scene}/sweep/sweep.png"]
    for name in sweep:
        out += targets(name, scenes)
    return sorted(set(out))


rule sweep_report:
    """Failure time, F_S minimum and runout of the variants against the swept value."""
    input:
        lambda wc: [f"results/{v}/report/summary.json" for v in SWEEP],
    output:
        json="results/{scene}/sweep/sweep.json",
        csv="results/{scene}/sweep/sweep.csv",
        png=report("results/{scene}/sweep/sweep.png", caption="../report/sweep.rst", category="Sweep"),
    params:
        sweep=lambda wc: json.dumps(SCENES[wc.scene]["sweep"]),
    log:
        "logs/{scene}/sweep_report.log",
    shell:
        "{PY} -m slidechain sweep_report {params.sweep:q} $(dirname {output.json}) {input} > {log} 2>&1" + STAGE_LINE
