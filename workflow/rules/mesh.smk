rule mesh_slope:
    """gmsh mesh of the layered section (MSH 2.2 with named physical groups)."""
    input:
        "results/{scene}/scene.json",
    output:
        msh="results/{scene}/mesh/mesh.msh",
        vtu="results/{scene}/mesh/mesh.vtu",
        tags="results/{scene}/mesh/tags.json",
        idp="results/{scene}/mesh/tags.idp",
        summary="results/{scene}/mesh/summary.json",
    log:
        "logs/{scene}/mesh_slope.log",
    benchmark:
        "benchmarks/{scene}/mesh_slope.tsv"
    shell:
        "{PY} -m slidechain mesh_slope {input} $(dirname {output.msh}) > {log} 2>&1" + STAGE_LINE


rule plot_mesh:
    """Figure of the mesh by region, with the sensors."""
    input:
        scene="results/{scene}/scene.json",
        summary="results/{scene}/mesh/summary.json",
    output:
        report("results/{scene}/report/mesh.png", caption="../report/mesh.rst", category="Mesh"),
    log:
        "logs/{scene}/plot_mesh.log",
    benchmark:
        "benchmarks/{scene}/plot_mesh.tsv"
    shell:
        "{PY} -m slidechain plot_mesh {input.scene} $(dirname {input.summary}) {output} > {log} 2>&1"
