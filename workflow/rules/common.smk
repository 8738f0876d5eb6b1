# Shared helpers: which files make up a scene's run.
import json


def targets(scene, scenes):
    """Everything `snakemake -j2` builds: the chosen scene's chain, and every scene's mesh."""
    out = [f"results/{scene}/mesh/summary.json", f"results/{scene}/report/mesh.png"]
    out += [f"results/{name}/mesh/summary.json" for name in sorted(scenes)]
    return sorted(set(out))


rule write_scene:
    """The validated scene with defaults filled: the one input every stage reads."""
    output:
        "results/{scene}/scene.json",
    params:
        scene=scene_of,
    log:
        "logs/{scene}/write_scene.log",
    run:
        Path(output[0]).write_text(json.dumps(params.scene, indent=2, sort_keys=True) + "\n")
