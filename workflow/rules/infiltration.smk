rule solve_richards:
    """2D Richards infiltration (FreeFEM): fields at the output times, sensors, mass balance.
    fields.json lists the fields/fields_<t>.vtu this run wrote; later stages read the fields
    through it only."""
    input:
        scene="results/{scene}/scene.json",
        msh="results/{scene}/mesh/mesh.msh",
        tags="results/{scene}/mesh/tags.json",
    output:
        input="results/{scene}/infiltration/input.txt",
        summary="results/{scene}/infiltration/summary.json",
        fields="results/{scene}/infiltration/fields.json",
        field_files=directory("results/{scene}/infiltration/fields"),
        pvd="results/{scene}/infiltration/fields.pvd",
        sensors="results/{scene}/infiltration/sensors.csv",
        mass="results/{scene}/infiltration/mass_balance.csv",
        solver_log="results/{scene}/infiltration/richards.log",
    log:
        "logs/{scene}/solve_richards.log",
    benchmark:
        "benchmarks/{scene}/solve_richards.tsv"
    shell:
        "{PY} -m slidechain solve_richards {input.scene} $(dirname {input.msh})"
        " $(dirname {output.summary}) > {log} 2>&1" + STAGE_LINE


rule plot_infiltration:
    """Water content and pore pressure over the section, sensor histories, wetting-front speed
    against the kinematic estimate."""
    input:
        scene="results/{scene}/scene.json",
        summary="results/{scene}/infiltration/summary.json",
        fields="results/{scene}/infiltration/fields.json",
        field_files="results/{scene}/infiltration/fields",
        sensors="results/{scene}/infiltration/sensors.csv",
    output:
        contours=report("results/{scene}/report/theta_contours.png", caption="../report/theta.rst",
                        category="Infiltration"),
        pore=report("results/{scene}/report/pore_pressure.png", caption="../report/pore_pressure.rst",
                    category="Infiltration"),
        sensors=report("results/{scene}/report/sensors.png", caption="../report/sensors.rst",
                       category="Infiltration"),
        front="results/{scene}/report/front_speed.json",
        measured="results/{scene}/report/measured_vs_model.json",
    log:
        "logs/{scene}/plot_infiltration.log",
    benchmark:
        "benchmarks/{scene}/plot_infiltration.tsv"
    shell:
        "{PY} -m slidechain plot_infiltration {input.scene} $(dirname {input.summary})"
        " $(dirname {output.contours}) > {log} 2>&1"
