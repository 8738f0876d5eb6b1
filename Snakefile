# slidechain: rainfall-induced landslide from the first drop of rain to the final deposit.
# Entry point: `snakemake -j2` runs the default scene (config/config.yaml);
# `snakemake -j2 --config scene_file=config/scenes/<name>.yaml` (or `make run CONFIG=...`) runs
# another one.
import os
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

min_version("9.0")

sys.path.insert(0, workflow.basedir)
from slidechain.core import integrity as ig  # noqa: E402
from slidechain.core import scene as sc  # noqa: E402
from slidechain.core.tools import apply_env  # noqa: E402

# The scene file is read by slidechain/core/scene.py only (plain safe YAML), then checked, and Snakemake
# gets the checked result as `config`. Snakemake's own loader (--configfile, the configfile
# directive) reads YAML through YTE, where `__use_yte__: true` makes `?expr` values run as Python
# before any check, so the workflow names its scene with `--config scene_file=FILE` (make run
# CONFIG=FILE passes it as SLIDECHAIN_SCENE_FILE, byte for byte) and refuses --configfile.
# Default: config/config.yaml. Any problem stops with one line (file, key, value, what is allowed).
try:
    SCENE_FILE = sc.scene_file_from(config, workflow.overwrite_configfiles, os.environ)
    _scene = sc.load_scene(SCENE_FILE)
    SCENES = sc.load_registry(Path(workflow.basedir) / "config")
    sc.check_name_is_its_own(_scene, SCENE_FILE, SCENES, Path(workflow.basedir) / "config")
except sc.SceneError as exc:
    print(exc, file=sys.stderr)
    sys.exit(1)
config.clear()
config.update(_scene)
validate(config, "workflow/schemas/scene.schema.yaml")
SCENE = config["scene"]["name"]
SCENES[SCENE] = config
# A sweep (scene key `sweep`) runs one variant scene per value, <scene>_s1, _s2, ... (the base
# scene itself is not run), and gathers them in results/<scene>/sweep/ (slidechain/report/sweep.py).
try:
    SWEEP = sc.expand_sweep(dict(config), SCENE_FILE)
except sc.SceneError as exc:
    print(exc, file=sys.stderr)
    sys.exit(1)
SCENES.update(SWEEP)
# Before Snakemake plans: results/, logs/, benchmarks/ must be writable (one line if not), and a
# recorded file that no longer matches its record (a truncated mesh.msh or fields_<t>.vtu) is
# removed with the output that records it, so the step that wrote it is redone
# (slidechain/core/integrity.py).
# (workflow.dryrun is known only once Snakemake executes; its output settings know it already)
DRY_RUN = bool(workflow.dryrun or getattr(workflow.output_settings, "dryrun", False))
try:
    if not DRY_RUN:
        ig.check_writable(".")
except RuntimeError as exc:
    print(exc, file=sys.stderr)
    sys.exit(1)
for _line in ig.sweep_damaged("results", sorted(SCENES), dry_run=DRY_RUN):
    print(_line, file=sys.stderr)
apply_env()
PY = sys.executable


def scene_of(wildcards):
    return SCENES[wildcards.scene]


include: "workflow/rules/common.smk"
include: "workflow/rules/mesh.smk"
include: "workflow/rules/infiltration.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/runout.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/sweep.smk"


rule all:
    input:
        sweep_targets(SCENE, SWEEP, SCENES) if SWEEP else targets(SCENE, SCENES),
    default_target: True
