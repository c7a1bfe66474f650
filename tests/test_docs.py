"""The documentation's sources cover what they must (the build itself runs in CI).

CI builds the site with the README's documentation command (``sphinx-build -W``: any
warning, an undocumented or badly formatted docstring included, fails it; every gallery
example runs). These tests check, without building, what that build cannot notice by
itself: a public name left out of the API reference, a gallery script that would not
run, a page of ``docs/`` that the table of contents would not show.
"""

import importlib.util
import re
from pathlib import Path

import frictionlab as fl

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _conf():
    spec = importlib.util.spec_from_file_location("frictionlab_docs_conf", DOCS / "conf.py")
    conf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conf)
    return conf


def test_every_public_name_is_in_the_api_reference():
    text = (DOCS / "api" / "index.rst").read_text(encoding="utf-8")
    entries = set(re.findall(r"^   ([A-Za-z_]\w*)$", text, flags=re.M))  # autosummary rows
    entries |= {m.rsplit(".", 1)[1] for m in re.findall(r"^\.\. autodata:: (\S+)", text, re.M)}
    entries |= {m.rsplit(".", 1)[1] for m in re.findall(r"^\.\. data:: (\S+)", text, re.M)}
    missing = sorted(set(fl.__all__) - entries)
    assert not missing, f"public names missing from docs/api/index.rst: {missing}"
    unknown = sorted(entries - set(fl.__all__))
    assert not unknown, f"docs/api/index.rst names what frictionlab does not export: {unknown}"


def test_every_gallery_example_is_executed_by_the_build():
    conf = _conf().sphinx_gallery_conf
    pattern = re.compile(conf["filename_pattern"])
    scripts = sorted((ROOT / "examples" / "gallery").glob("*.py"))
    assert len(scripts) >= 4  # paper figures, design, stability, own axis
    for script in scripts:
        assert pattern.search("/" + script.name), f"{script.name} would not be executed"
    assert conf["abort_on_example_error"] is True


def test_every_docs_page_is_in_the_table_of_contents():
    conf = _conf()
    listed = "\n".join(
        [conf._pages(conf.GUIDE_PAGES), conf._pages(conf.THEORY_PAGES), conf._notes()]
    ).split()
    pages = sorted(p.stem for p in DOCS.glob("*.md") if p.stem != "index")
    assert sorted(listed) == pages  # each page once, none left out
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    assert all(token in index for token in ("@GUIDE@", "@THEORY@", "@NOTES@"))


def test_the_readme_documentation_command_fails_on_warnings():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    after = readme.split("<!-- docs-command -->", 1)[1]
    command = re.search(r"```bash\n(.*?)\n```", after, flags=re.S).group(1)
    assert "sphinx-build -W --keep-going" in command and " docs " in command
    assert "docs-command" in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def test_the_gallery_saves_figures_built_without_pyplot(tmp_path):
    # frictionlab.analysis.plots builds its figures this way (a Figure on an Agg canvas).
    import matplotlib.pyplot as plt

    spec = importlib.util.spec_from_file_location("scrapers", DOCS / "gallery_scrapers.py")
    scrapers = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(scrapers)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    unmanaged = Figure()
    FigureCanvasAgg(unmanaged)
    unmanaged.subplots().plot([0, 1])
    managed = plt.figure()
    paths = iter(tmp_path / f"image_{i}.png" for i in range(10))
    block_vars = {"example_globals": {"a": unmanaged, "b": managed}, "image_path_iterator": paths}
    rst = scrapers.unmanaged_matplotlib_figures(None, block_vars, {"src_dir": str(tmp_path)})
    plt.close(managed)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["image_0.png"]  # pyplot's left out
    assert "image_0.png" in rst
    # A later block saves nothing again, not even pyplot's figure now that it is closed.
    scrapers.unmanaged_matplotlib_figures(None, block_vars, {"src_dir": str(tmp_path)})
    assert len(list(tmp_path.iterdir())) == 1
