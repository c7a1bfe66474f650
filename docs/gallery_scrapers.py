"""A sphinx-gallery image scraper for figures that pyplot does not manage.

``frictionlab.plotting`` builds its figures without pyplot (a ``Figure`` with an Agg
canvas: no global state), so sphinx-gallery's matplotlib scraper, which collects
pyplot's figures, does not see them. This one saves every such ``Figure`` that the
example holds in a variable, once, after the block that made it. It runs before the
matplotlib scraper, while pyplot's own figures still have their manager.
"""

from __future__ import annotations


def unmanaged_matplotlib_figures(block, block_vars: dict, gallery_conf: dict) -> str:
    """Save the example's unmanaged matplotlib figures; return their reST."""
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    paths = []
    for value in list(block_vars["example_globals"].values()):
        if not isinstance(value, Figure) or getattr(value, "_gallery_scraped", False):
            continue
        value._gallery_scraped = True  # seen: never again (pyplot's lose their manager)
        if getattr(value.canvas, "manager", None) is not None:
            continue  # pyplot's; the matplotlib scraper (after this one) saves it
        path = next(block_vars["image_path_iterator"])
        value.savefig(path, dpi=100)
        paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])
