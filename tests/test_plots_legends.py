"""The pictures' legends and labels against what is drawn (matplotlib objects, not pixels): every legend entry is
a drawn artist inside the frame or an explicit off-scale arrow on its edge; the ratio sweep's rejected gearheads
grouped by their first reason; the shortlist's labels apart, in ms, with names; greyscale-distinct series."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.text import Text
from selection_helpers import MOVE_TOML, small_catalog

from motorsel.core.engine import REASON_TEXT
from motorsel.explain import Coupling, explain
from motorsel.move import parse_move_text
from motorsel.plots.explain_figs import FIGURES
from motorsel.plots.shortlist import figure_shortlist
from motorsel.selection import rank

COUPLINGS = {
    "gear": Coupling(),
    "gearhead": Coupling("gearhead", gearhead_vendor="maxon", gearhead_part_number="203115"),
    "direct": Coupling("direct"),
}


@pytest.fixture(scope="module")
def explained():
    req, cat = parse_move_text(MOVE_TOML), small_catalog()
    return {k: explain(req, "maxon", "148867", cat, coupling=c) for k, c in COUPLINGS.items()}


@pytest.fixture(scope="module")
def ranked():  # every coupling (--expand): each kind drawn
    return rank(parse_move_text(MOVE_TOML), small_catalog(), include_infeasible=True, top=0, expand=True)


def _labelled(ax):
    """The artists that carry a legend label."""
    arts = [*ax.get_lines(), *ax.collections, *ax.patches]
    return [a for a in arts if a.get_label() and not a.get_label().startswith("_")]


def _style(ln) -> tuple:
    """What tells a line from another in greyscale: marker and dash pattern (the named style is not enough:
    matplotlib calls every custom dash pattern "--"); a filled range by its hatch and its grey (luminance)."""
    if not hasattr(ln, "get_marker"):  # a filled range (a Polygon)
        r, g, b, a = ln.get_facecolor()
        return ("fill", ln.get_hatch(), round(a * (0.299 * r + 0.587 * g + 0.114 * b) + (1 - a), 2))
    return (ln.get_marker(), ln.get_linestyle(), tuple(ln._dash_pattern[1] or ()))


def _inside(ax, ln) -> bool:
    """Some point of ``ln`` within the frame (display space: an axhline's x is in axes units); a filled range:
    some of its area."""
    if not hasattr(ln, "get_xdata"):
        return bool(ln.get_path().transformed(ln.get_transform()).intersects_bbox(ax.get_window_extent(), filled=True))
    x, y = np.asarray(ln.get_xdata(), dtype=float), np.asarray(ln.get_ydata(), dtype=float)
    xa = ln.get_transform().transform(np.column_stack([x, y]))
    box = ax.get_window_extent()
    return bool(np.any((xa[:, 0] >= box.x0 - 0.5) & (xa[:, 0] <= box.x1 + 0.5) & (xa[:, 1] >= box.y0 - 0.5)
                       & (xa[:, 1] <= box.y1 + 0.5)))  # fmt: skip


@pytest.mark.parametrize("coupling", list(COUPLINGS))
@pytest.mark.parametrize("name", ["speed_torque", "ratio_sweep"])
def test_legend_entries_are_drawn_inside_the_frame(explained, coupling, name) -> None:
    fig = FIGURES[name](explained[coupling])
    fig.canvas.draw()
    ax = fig.axes[0]
    arts = _labelled(ax)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [a.get_label() for a in arts]
    for a in arts:
        if not hasattr(a, "get_xdata"):
            continue  # the free-gear range (a span)
        assert _inside(ax, a), a.get_label()
        off = a.get_label().endswith("(off scale)")
        assert off == (a.get_gid() or "").endswith("_offscale"), a.get_label()


def test_speed_torque_names_no_line_it_does_not_draw(explained) -> None:
    """The limit lines in the legend are drawn with data in the frame; the off-scale ones are edge arrows."""
    for ex in explained.values():
        fig = FIGURES["speed_torque"](ex)
        fig.canvas.draw()
        ax = fig.axes[0]
        for a in _labelled(ax):
            if a.get_gid() and a.get_gid().endswith("_offscale"):
                x, y = a.get_xdata()[0], a.get_ydata()[0]
                (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
                assert x in (x0, x1) or y in (y0, y1), a.get_label()  # on the edge, pointing out


@pytest.mark.parametrize("coupling", list(COUPLINGS))
def test_ratio_sweep_groups_rejected_gearheads_by_first_reason(explained, coupling) -> None:
    ex = explained[coupling]
    gh = ex.curves["ratio_sweep"]["gearheads"]
    ok = np.asarray(gh["feasible"], dtype=bool)
    why = np.asarray(gh["first_reason"], dtype=object)
    assert all(w == "" for w in why[ok]) and all(w in REASON_TEXT.values() for w in why[~ok])
    fig = FIGURES["ratio_sweep"](ex)
    ax = fig.axes[0]
    groups = {ln.get_gid().split(":", 1)[1]: ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith(
        "gearheads_rejected:")}  # fmt: skip
    assert set(groups) == set(why[~ok])
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    for reason, ln in groups.items():
        sel = ~ok & (why == reason)
        np.testing.assert_array_equal(ln.get_xdata(), np.asarray(gh["ratio"])[sel])
        assert ln.get_label() in texts
        assert ln.get_label().startswith(f"rejected: {reason} ({int(sel.sum())}")
    assert len({ln.get_marker() for ln in groups.values()}) == len(groups)
    assert len(set(why[~ok])) >= 2 or coupling != "gear"  # the test catalogue rejects for more than one reason


@pytest.mark.parametrize("name", ["speed_torque", "ratio_sweep"])
def test_explain_series_are_distinct_in_greyscale(explained, name) -> None:
    for ex in explained.values():
        ax = FIGURES[name](ex).axes[0]
        styles = [_style(a) for a in _labelled(ax) if hasattr(a, "get_marker")]
        assert len(styles) == len(set(styles)), styles


@pytest.mark.parametrize("kind", ["power", "time"])
def test_shortlist_labels_apart_named_and_in_ms(ranked, kind) -> None:
    fig = figure_shortlist(ranked, kind)
    fig.canvas.draw()
    ax = fig.axes[0]
    labels = [t for t in ax.texts if (t.get_gid() or "").startswith("rank_label:")]
    ranks = sorted(int(t.get_gid().split(":")[1]) for t in labels)
    top = sorted(r for r in ranked.columns(ranked.indices())["rank"] if r is not None and r <= 10)
    assert ranks == top and top  # the test catalogue ranks few feasible candidates; see the test below
    boxes = [Text.get_window_extent(t) for t in labels]
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b)
    names = next(t for a in fig.axes for t in a.texts if t.get_gid() == "names").get_text().splitlines()
    assert len(names) == 1 + len(top) and [int(r.split()[0]) for r in names[1:]] == top
    assert "supply ≤ 48 V" in fig._suptitle.get_text()
    styles = [_style(ln) for ln in _labelled(ax) if hasattr(ln, "get_marker")]
    assert len(styles) == len(set(styles))
    if kind == "time":
        assert ax.get_ylabel().endswith("[ms]")
        drawn = {ln.get_gid(): ln for ln in ax.get_lines() if ln.get_gid()}
        idx = ranked.indices()
        coupling = np.asarray(ranked.columns(idx)["coupling"], dtype=object)
        for name in ("gear", "gearhead", "direct"):
            np.testing.assert_array_equal(drawn[name].get_ydata(),
                                          ranked.engine.min_move_time[idx[coupling == name]] * 1e3)  # fmt: skip


def test_labels_of_coinciding_points_fan_out() -> None:
    """Ten labels at one point (a motor's gearheads share tau_s and P_m) are placed without overlapping."""
    from motorsel.plots.paper_figs import _new_figure
    from motorsel.plots.shortlist import _place_labels

    fig = _new_figure(7.5, 5.5)
    ax = fig.subplots()
    ax.plot([1.0, 2.0, 2.0], [1.0, 1.0, 1.01], "o")
    points = [(2.0, 1.0, str(k)) for k in range(1, 9)] + [(2.0, 1.01, "9"), (1.0, 1.0, "10")]
    texts = _place_labels(fig, ax, points)
    fig.canvas.draw()
    boxes = [Text.get_window_extent(t) for t in texts]  # the text itself, not its leader line
    assert [t.get_text() for t in texts] == [p[2] for p in points]
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1 :])


def test_the_utilisation_bars_of_a_move_the_servo_cannot_make() -> None:
    """A servo drive out of reach: its limits other than the current have no value to judge ("no move" in the
    limits table); the picture says so instead of "no limit given"."""
    from types import SimpleNamespace

    from motorsel.plots.explain_utilisation import bars, figure_utilisation

    limits = [{"check": c, "value": 1.0, "limit": 2.0, "margin": None, "status": "no move"}
              for c in ("supply voltage", "peak motor speed", "average motor dissipation")]  # fmt: skip
    limits.insert(1, {"check": "peak current", "value": 10.0, "limit": 10.0, "margin": 0.0, "status": "ok"})
    ex = SimpleNamespace(candidate={"coupling": "direct", "continuous_current": 1.0,
                                    "continuous_torque_utilisation": 3.0},
                         limits=limits, motor={"vendor": "v", "part_number": "p"},
                         move=SimpleNamespace(cycle=(), drive_mode="servo", profile="optimal"))  # fmt: skip
    rows = bars(ex)
    assert [r["status"] for r in rows] == ["no move", "ok", "no move", "no move"]
    assert [r["share"] for r in rows] == [None, 1.0, None, None]
    fig = figure_utilisation(ex)
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts.count("no move in the time: the drive's current limit cannot make it") == 3
    assert "no limit given" not in texts
