# slidechain: rainfall-induced landslide from the first drop of rain to the final deposit.
# Entry point: `snakemake -j2` runs the default scene (config/config.yaml);
# `snakemake -j2 --configfile config/scenes/<name>.yaml` runs another one.
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

min_version("9.0")

sys.path.insert(0, workflow.basedir)
from scripts import scene as sc  # noqa: E402
from scripts.toolenv import apply_env  # noqa: E402

configfile: "config/config.yaml"

# Snakemake merges --configfile over the configfile above; a scene must stand alone, so the
# scene is the last file named (or the default), read and checked by scripts/scene.py, which
# stops with one clean message (file, key, value, what is allowed) before any rule runs.
SCENE_FILE = str(workflow.overwrite_configfiles[-1]) if workflow.overwrite_configfiles \
    else "config/config.yaml"
try:
    _scene = sc.load_scene(SCENE_FILE)
    SCENES = sc.load_registry(Path(workflow.basedir) / "config")
except sc.SceneError as exc:
    print(exc, file=sys.stderr)
    sys.exit(1)
config.clear()
config.update(_scene)
validate(config, "workflow/schemas/scene.schema.yaml")
SCENE = config["scene"]["name"]
SCENES[SCENE] = config
apply_env()
PY = sys.executable


def scene_of(wildcards):
    return SCENES[wildcards.scene]


include: "workflow/rules/common.smk"
include: "workflow/rules/mesh.smk"
include: "workflow/rules/infiltration.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/runout.smk"


rule all:
    input:
        targets(SCENE, SCENES),
    default_target: True
