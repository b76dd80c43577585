"""Scenes: strict loading (one test per kind of error), resolved TOML round trip,
built-in scenes, sweeps."""

import pytest

from compare.scene import Scene, SceneError, TimeSpec

BASE = """
name = "t"
[material]
p = 1.5
delta0 = 0.01
[solvers.lattice]
[solvers.characteristics]
[outputs]
profile_times = [0.0, "0.5 Ts"]
"""


def load(text, source="scene.toml"):
    return Scene.from_toml(text, source=source)


@pytest.mark.parametrize(("text", "match"), [
    ("[materia]\np = 1.5\n", r"scene.toml: unknown table \[materia\]; allowed: .*material"),
    ("[material]\nq = 1.5\n", r"scene.toml: \[material\] unknown key `q`; allowed: p, delta0"),
    ("[initial]\ncentre = 3.0\n", r"unknown key `centre`.*did you mean `center`"),
    ("[material]\np = \"1.5\"\n", r"\[material\] p = '1.5' is not allowed; allowed: a number"),
    ("[material]\np = -1.0\n", r"\[material\] p = -1.0 is not allowed; allowed: a finite "
                               r"number in \(0, 50\]"),
    ("[material]\ndelta0 = -0.1\n", r"delta0 = -0.1 is not allowed"),
    ("[chain]\nsites = 2\n", r"\[chain\] sites = 2 is not allowed; allowed: an integer >= 3"),
    ("[chain]\nboundary = \"free\"\n", r"boundary = 'free' is not allowed; allowed: "
                                       r"one of 'fixed', 'periodic'"),
    ("[initial]\ndirection = 2\n", r"direction = 2 is not allowed; allowed: one of 1, -1"),
    ("[outputs]\nprofile_times = [\"half Ts\"]\n", r"profile_times = \['half Ts'\] is not "
                                                   r"allowed; allowed: a time >= 0"),
    ("[outputs]\nprofile_times = [-1.0]\n", r"allowed: a time >= 0"),
    ("[outputs]\nshock_time = \"yes\"\n", r"shock_time = 'yes' is not allowed"),
    ("[outputs]\ndetectors = [\"humps\"]\n", r"detectors = \['humps'\] is not allowed; "
                                             r"allowed: names from: .*hump"),
    ("[outputs]\nscores = [\"l3\"]\n", r"scores = \['l3'\] is not allowed"),
    ("[solvers.muscle]\n", r"unknown table \[solvers.muscle\]; allowed: lattice, "),
    ("[solvers.muscl]\nlimiter = \"vanleer\"\n", r"\[solvers.muscl\] .*`limiter`"),
    ("[solvers.muscl]\ncfl = 2.0\n", r"\[solvers.muscl\] .*`cfl`"),
    ("[solvers.godunov]\nwidth = 2\n", r"\[solvers.godunov\] .*no option"),
    ("[solvers.lattice]\nintegrator = \"rk4\"\n", r"integrator = 'rk4' is not allowed; "
                                                  r"allowed: verlet"),
    ("[effects]\ncontact_loss = false\n", r"contact_loss = false needs an integer p"),
    ("[effects]\npiston = { velocity = 0.1 }\n[chain]\nboundary = \"periodic\"\n",
     r"piston needs \[chain\] boundary = 'fixed'"),
    ("[effects]\nstriker = { speed = 0.1 }\n", r"striker = .* is not allowed; allowed: "
                                               r"a table \{ velocity"),
    ("[effects]\nmasses = [1.0, -2.0]\n", r"masses = \[1.0, -2.0\] is not allowed"),
    ("[outputs]\nscores = [\"l1\"]\n", r"scores need a continuum method"),
    ("[sweep]\nkey = \"material.p\"\n", r"unknown table \[sweep\]; allowed: .*outputs"),
    ("[material\np = 1\n", r"scene.toml: not valid TOML"),
])
def test_scene_rejects_with_file_key_value_and_allowed(text, match):
    with pytest.raises(SceneError, match=match):
        load(text)


def test_scene_missing_file_lists_builtin_scenes(tmp_path):
    with pytest.raises(SceneError, match="cannot read the scene file.*fig1a"):
        Scene.load(tmp_path / "nope.toml")


def test_scene_defaults_and_resolved_toml_round_trip():
    scene = load(BASE)
    assert scene.p == 1.5 and scene.eps == 1.0 and scene.effects["contact_loss"] is True
    again = Scene.from_toml(scene.to_toml())
    assert again.to_dict() == scene.to_dict()
    assert scene.outputs["profile_times"] == (TimeSpec(0.0), TimeSpec(0.5, True))


def test_scene_times_in_units_of_ts_need_a_prediction():
    assert TimeSpec.parse("0.5 Ts").resolve(100.0) == 50.0
    assert TimeSpec.parse(3).resolve(None) == 3.0
    with pytest.raises(SceneError, match="in units of Ts"):
        TimeSpec.parse("1 Ts").resolve(float("inf"))


def test_builtin_scenes_cover_every_panel_and_load():
    from compare.scene import builtin_scenes

    names = builtin_scenes()
    assert {"fig1a", "fig1b", "fig1c", "fig2a", "fig2b", "fig2c",
            "fig3a", "fig3b", "fig4a", "fig4b"} <= set(names)
    for name in names:
        Scene.load(name)


def test_builtin_sweep_points_are_its_base_scene_over_p():
    from compare.sweeps import Sweep

    sweep = Sweep.load("fig3a")
    points = [pt.scene for pt in sweep.points()]
    assert [pt.p for pt in points] == list(sweep.axes["material.p"])
    assert all(pt.delta0 == 0.001 for pt in points)
    assert Scene.load("fig3a").to_toml() == sweep.base.to_toml()


def test_scene_replace_validates_again():
    scene = load(BASE)
    assert scene.replace(**{"material.p": 0.5}).p == 0.5
    with pytest.raises(SceneError, match="p = -2"):
        scene.replace(**{"material.p": -2})
