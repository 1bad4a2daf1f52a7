"""Broken recipes give file:line:column, the key path, and close matches or install hints."""

from __future__ import annotations

import textwrap

import pytest
from example_plugins import EXAMPLE

from vcm_core.recipe import RecipeError, load_recipe


def write(tmp_path, text: str):
    path = tmp_path / "r.yaml"
    path.write_text(textwrap.dedent(text).lstrip())
    return path


GOOD = """
vcm: 1
scene:
  name: t
steps:
  - use: example.boxes
    with: {count: 2}
outputs:
  - {format: glb, path: out/t.glb}
"""


@pytest.fixture
def registry(vcm_registry):
    return vcm_registry("core", extra=[EXAMPLE])


def problems(path, registry, **kw):
    with pytest.raises(RecipeError) as exc:
        load_recipe(path, registry, **kw)
    return exc.value.problems, str(exc.value)


def test_good_recipe_loads(tmp_path, registry):
    recipe = load_recipe(write(tmp_path, GOOD), registry)
    assert [s.use for s in recipe.steps] == ["example.boxes"]
    assert recipe.steps[0].options == {"count": 2, "size_m": 10.0}
    assert recipe.outputs[0].path == tmp_path / "out" / "t.glb"


def test_typo_in_component_name(tmp_path, registry):
    path = write(tmp_path, GOOD.replace("example.boxes", "example.boxs"))
    (p,), text = problems(path, registry)
    assert (p.mark.line, p.mark.column) == (5, 10)
    assert p.path == ("steps", 0, "use")
    assert "unknown component 'example.boxs'" in p.message
    assert p.hints[0].startswith("did you mean: example.boxes")
    assert f"{path}:5:10: error:" in text and "==> At key: steps[0].use" in text


def test_unknown_component_of_a_known_package_says_what_to_install(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("example.boxes", "gis.buildings")), registry)
    assert any("vcm-gis" in h and "pip install ./plugins/gis" in h for h in p.hints)


def test_unknown_key_in_step_options(tmp_path, registry):
    path = write(tmp_path, GOOD.replace("{count: 2}", "{count: 2, sise_m: 4}"))
    (p,), _ = problems(path, registry)
    assert p.path == ("steps", 0, "with", "sise_m")
    assert (p.mark.line, p.mark.column) == (6, 22)
    assert "unknown key 'sise_m'" in p.message and "did you mean: size_m?" in p.hints


def test_unknown_top_level_key(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD + "outptus: []\n"), registry)
    assert p.path == ("outptus",) and p.mark.line == 9 and "did you mean: outputs?" in p.hints


def test_wrong_type(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("{count: 2}", "{count: two}")), registry)
    assert p.path == ("steps", 0, "with", "count")
    assert (p.mark.line, p.mark.column) == (6, 19)
    assert "must be an integer" in p.message and "'two'" in p.message


def test_out_of_range(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("{count: 2}", "{count: 500}")), registry)
    assert "at most 100" in p.message and p.mark.line == 6


def test_bad_indent_is_a_yaml_error_with_its_line(tmp_path, registry):
    bad = GOOD.replace("    with: {count: 2}", "   with: {count: 2}")
    (p,), text = problems(write(tmp_path, bad), registry)
    assert "YAML syntax error" in p.message
    assert p.mark.line == 6
    assert f"{tmp_path / 'r.yaml'}:6:" in text


def test_duplicate_key(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("  name: t", "  name: t\n  name: u")), registry)
    assert "duplicate key 'name'" in p.message and p.mark.line == 4


def test_schema_version(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("vcm: 1", "vcm: 2")), registry)
    assert "unsupported recipe schema version 2" in p.message and p.mark.line == 1


def test_unknown_output_format(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("format: glb", "format: glbb")), registry)
    assert p.path == ("outputs", 0, "format") and p.hints[0].startswith("did you mean: glb")


def test_all_problems_reported_at_once_in_file_order(tmp_path, registry):
    bad = GOOD.replace("example.boxes", "example.boxs").replace("format: glb", "format: xyz") + "extra: 1\n"
    probs, _ = problems(write(tmp_path, bad), registry)
    assert [p.mark.line for p in probs] == sorted(p.mark.line for p in probs)
    assert len(probs) == 3


def test_output_path_may_not_escape(tmp_path, registry):
    (p,), _ = problems(write(tmp_path, GOOD.replace("out/t.glb", "../t.glb")), registry)
    assert p.path == ("outputs", 0, "path")


def test_location_rules(tmp_path, registry):
    bad = GOOD.replace("  name: t", "  name: t\n  location: {lat: 95, postcode: X}")
    probs, _ = problems(write(tmp_path, bad), registry)
    messages = " | ".join(p.message for p in probs)
    assert "at most 90" in messages and "either a postcode or lat/lon" in messages


def test_set_overrides_and_their_errors(tmp_path, registry):
    path = write(tmp_path, GOOD)
    recipe = load_recipe(path, registry, overrides=["steps[0].with.count=5", "scene.name=other"])
    assert recipe.steps[0].options["count"] == 5 and recipe.name == "other"
    (p,), text = problems(path, registry, overrides=["steps[0].with.count=lots"])
    assert p.mark.file == "--set" and "must be an integer" in p.message
    (p,), _ = problems(path, registry, overrides=["steps[3].with.count=1"])
    assert "no such list item" in p.message
    (p,), _ = problems(path, registry, overrides=["nonsense"])
    assert "PATH=VALUE" in p.message


def test_out_dir_moves_outputs(tmp_path, registry):
    recipe = load_recipe(write(tmp_path, GOOD), registry, out_dir=tmp_path / "elsewhere")
    assert recipe.outputs[0].path == tmp_path / "elsewhere" / "out" / "t.glb"


def test_digest_depends_on_content_only(tmp_path, registry):
    a = load_recipe(write(tmp_path, GOOD), registry).digest
    other = tmp_path / "sub"
    other.mkdir()
    b = load_recipe(write(other, GOOD), registry).digest
    c = load_recipe(write(other, GOOD.replace("count: 2", "count: 3")), registry).digest
    assert a == b != c


@pytest.mark.parametrize("written,hint", [
    ("1e1", "YAML reads 1e1 as text; write it as 1.0e+1"),
    ("1.25e2", "YAML reads 1.25e2 as text; write it as 1.25e+2"),
    ("5E-1", "YAML reads 5E-1 as text; write it as 5.0e-1"),
    ("'12'", "write it without quotes: 12"),
    ("ten", None),
])
def test_a_number_yaml_read_as_text_says_how_to_write_it(tmp_path, registry, written, hint):
    import yaml

    (p,), text = problems(write(tmp_path, GOOD.replace("{count: 2}", f"{{count: 2, size_m: {written}}}")), registry)
    assert p.path == ("steps", 0, "with", "size_m") and "must be a number, got a string" in p.message
    assert p.hints == ((hint,) if hint else ())
    if hint and "write it as" in hint:
        assert yaml.safe_load(hint.rsplit(" ", 1)[1]) == float(written)  # the advice is a number to YAML


def test_text_yaml_read_as_a_date_or_a_base_60_number_says_to_quote_it():
    import yaml

    from vcm_core.params import Param

    text = Param("str", "", "a day YYYY-MM-DD, or a time HH:MM")
    for written, hint in (("2026-06-21", "YAML reads 2026-06-21 as a date; quote it: '2026-06-21'"),
                          ("10:00", "if you wrote a time such as 10:00, quote it"),
                          ("7:05:09", "if you wrote a time such as 7:05:09, quote it")):
        value = yaml.safe_load(f"v: {written}")["v"]
        _, (issue,) = text.check(value, ("time",), None)
        assert issue.message.startswith("must be a string") and issue.hints[0].startswith(hint), issue.hints
    _, (issue,) = text.check(7, ("time",), None)
    assert issue.hints == ()
    _, (issue,) = Param("str", "", "a name").check(600, ("name",), None)
    assert issue.hints == ()  # a number given for a name is no time


def test_a_list_of_fixed_length_names_the_count_and_what_it_holds():
    import pytest

    from vcm_core.params import Param

    position = Param("list", [0.0, 0.0], "[east, north] metres", item=Param("float"), length=2)
    assert position.check([1, 2], ("p",), None) == ([1.0, 2.0], [])
    _, (issue,) = position.check([1, 2, 3], ("p",), None)
    assert (issue.message, issue.hints) == ("must have 2 entries, got 3", ("[east, north] metres",))
    assert position.describe()["length"] == 2
    with pytest.raises(ValueError, match="length= is for list parameters"):
        Param("float", 1.0, "x", length=2)


@pytest.mark.parametrize("output,problem", [
    ("{format: glb, path: out/t.png}", "out/t.png ends in .png, the suffix of png files, but this output writes glb"),
    ("{format: glb, path: out/t.PNG}", "out/t.PNG ends in .PNG, the suffix of png files"),
    ("{format: glb, path: out/t.bin}", None),  # a suffix no format claims is the recipe's choice
    ("{format: geojson, path: out/t.json}", None),  # one of the format's own
])
def test_an_output_named_with_another_formats_suffix_is_a_problem(tmp_path, vcm_registry, output, problem):
    registry = vcm_registry("core", extra=[EXAMPLE])
    path = write(tmp_path, GOOD.replace("{format: glb, path: out/t.glb}", output))
    if problem is None:
        load_recipe(path, registry)
        return
    (p,), _ = problems(path, registry)
    assert p.path == ("outputs", 0, "path") and p.message.startswith(problem)
    assert p.hints[0].startswith("name it out/t.glb, or give format: png")
