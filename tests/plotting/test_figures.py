"""One convention for every figure: envelope of bounded size, one angle unit, the modes'
order, the legend outside the data (issue 10, item 6; issue 11, item 5)."""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.plotting import angle_unit, envelope, plot_case, plot_comparison, plot_result
from frictionlab.plotting._style import ENVELOPE_BINS

MODES = ("none", "fixed", "adaptive")
BOUND = 2 * ENVELOPE_BINS + 2  # points per line, whatever the trace rate (envelope)


def _lines(fig):
    return [line for ax in fig.axes for line in ax.get_lines()]


@pytest.fixture(scope="module")
def three_modes():
    # Drawn in a scrambled order, so that the legend's order is the figure's doing.
    return [
        fl.simulate(fl.paper_scenario("coulomb-62.8", mode), t_end=0.5, dt=1e-5)
        for mode in ("adaptive", "none", "fixed")
    ]


@pytest.mark.parametrize("rate", [1e3, 1e5])
def test_point_count_is_bounded_whatever_the_rate(rate):
    # 1 s at dt = 1e-5: 1001 samples at 1 kHz, 100 001 (every step) at 100 kHz.
    result = fl.simulate(
        fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=1.0, dt=1e-5, output_rate=rate
    )
    assert result.t.size == round(rate) + 1
    fig = plot_result(result)
    sizes = [len(line.get_xdata()) for line in _lines(fig)]
    assert max(sizes) <= BOUND
    if rate == 1e5:
        assert max(sizes) < result.t.size / 20  # decimated, not drawn sample by sample


def test_envelope_keeps_every_extreme_and_the_ends():
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 2.0, 1_000_003)  # not a multiple of the bins
    y = rng.normal(size=t.size)
    te, ye = envelope(t, y, bins=1000)
    assert te.size <= 2 * 1000 + 2
    assert np.all(np.diff(te) >= 0)  # in time order
    assert (te[0], te[-1]) == (t[0], t[-1])
    # Each run of ceil(n / bins) samples contributes its own minimum and maximum.
    size = -(-t.size // 1000)
    for k in (0, 517, t.size // size):
        run = y[k * size : (k + 1) * size]
        assert run.min() in ye and run.max() in ye
    assert ye.max() == y.max() and ye.min() == y.min()


def test_envelope_passes_short_series_and_gaps_through():
    t = np.arange(10.0)
    te, ye = envelope(t, t**2, bins=5)
    np.testing.assert_array_equal(ye, t**2)
    y = np.full(10_000, np.nan)  # w_hat without an observer: all NaN, drawn as a gap
    y[5000:] = 1.0
    te, ye = envelope(np.arange(10_000.0), y, bins=10)
    assert np.isnan(ye[:5]).all() and (ye[-5:] == 1.0).all()
    with pytest.raises(ValueError, match="one length"):
        envelope(np.arange(3.0), np.arange(4.0))


def test_angle_unit_follows_the_signal_size():
    assert angle_unit([0.02, -0.02]) == (1e3, "mrad")  # the paper's ±20 mrad
    assert angle_unit([2.0]) == (1.0, "rad")
    assert angle_unit([5e-4], [np.nan]) == (1e6, "µrad")


def test_position_and_error_share_the_unit_said_on_the_axis(three_modes):
    fig = plot_comparison(three_modes)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels[0] == "position θ (mrad)" and labels[1] == "tracking error e (mrad)"
    # The data are in that unit: the reference's level is 20 mrad.
    ref = next(line for line in fig.axes[0].get_lines() if line.get_linestyle() == "--")
    assert np.nanmax(ref.get_ydata()) == pytest.approx(20.0)
    paper = fl.get_scenario("paper-coulomb-62.8-adaptive")
    big = fl.Scenario(
        **{
            **dict(paper),
            "reference": fl.SquareWave(amplitude=2.0, frequency=0.1),
            "settings": fl.SimulationSettings(t_end=0.2, dt=1e-5),
        }
    )
    fig = plot_result(fl.simulate(big))
    labels = [ax.get_ylabel() for ax in fig.axes][:2]
    assert labels == ["position θ (rad)", "tracking error e (rad)"]


@pytest.mark.parametrize("draw", ["compare", "reproduce"])
def test_compare_order_layering_and_legend_clear_of_data(three_modes, draw):
    if draw == "compare":
        fig = plot_comparison(three_modes)
    else:
        fig = plot_case(three_modes, ("adaptive", "none", "fixed"), title="t")
    (legend,) = fig.legends
    fig.canvas.draw()
    # As the legend reads, row by row from the top: the paper's order none, fixed,
    # adaptive in its first row, whatever order the runs came in.
    placed = [(-round(t.get_window_extent().y0 / 5), t.get_window_extent().x0, t.get_text())
              for t in legend.get_texts()]  # fmt: skip
    reading = [text for _, _, text in sorted(placed)]
    assert reading[:3] == ["no compensation", "fixed, misidentified", "adaptive observer"]
    # No axes carries a legend of its own, and the figure's legend overlaps no axes.
    assert all(ax.get_legend() is None for ax in fig.axes)
    box = legend.get_window_extent()
    for ax in fig.axes:
        assert not box.overlaps(ax.get_window_extent())
    # The fixed compensation's chattering band is beneath the other modes.
    fixed_colour = fl.plotting.MODE_STYLE["fixed"][0]
    ax = fig.axes[1]
    z_fixed = [line.get_zorder() for line in ax.get_lines() if line.get_color() == fixed_colour]
    z_other = [
        line.get_zorder()
        for line in ax.get_lines()
        if line.get_color() in (fl.plotting.MODE_STYLE[m][0] for m in ("none", "adaptive"))
    ]
    assert max(z_fixed) < min(z_other)


def test_runs_of_one_mode_get_one_colour_each(three_modes):
    adaptive = three_modes[0]
    fig = plot_comparison([adaptive, adaptive], labels=["K = 72", "K = 72 again"])
    colours = {line.get_color() for line in fig.axes[0].get_lines()[:2]}
    assert len(colours) == 2
