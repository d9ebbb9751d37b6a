"""The towing animation: one self-contained HTML file that a real headless browser (Debian's
Chromium, installed by .ci/run) loads without errors and draws the scene in."""

import shutil
import subprocess

import pytest
from matplotlib.image import imread

from ppc_drake.cli import main

CHROMIUM = shutil.which("chromium")
# The flags of a closed network (no background connections) and of a machine without a GPU.
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-logging=stderr",
    "--v=0",
    "--window-size=900,650",
]


@pytest.fixture(scope="module")
def animation(tmp_path_factory):
    out = tmp_path_factory.mktemp("animation") / "towing.html"
    code = main(["animate", "towing", "--duration", "200", "--out", str(out)])
    assert code == 0
    return out


def test_the_page_needs_nothing_from_the_network(animation):
    """Meshcat's scripts are inlined: no script or stylesheet is fetched from elsewhere."""
    html = animation.read_text()
    assert '<script src="http' not in html and '<link href="http' not in html
    assert html.count("<script") >= 1 and len(html) > 100_000  # the viewer itself is in the file


@pytest.mark.skipif(
    CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)"
)
def test_headless_chromium_loads_and_draws_the_scene(animation, tmp_path):
    """No uncaught script error, and the screenshot shows the tug, the truss and the boxes: the
    background is a grey-blue gradient (B at most 0.12 above R), the truss is orange and the tug
    gold (R at least 0.15 above B), so a page that loaded but drew nothing fails."""
    shot = tmp_path / "shot.png"
    run = subprocess.run(
        [
            CHROMIUM,
            *FLAGS,
            f"--user-data-dir={tmp_path / 'profile'}",
            "--virtual-time-budget=4000",
            f"--screenshot={shot}",
            animation.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    console = [line for line in run.stderr.splitlines() if "CONSOLE" in line]
    errors = [
        line
        for line in console
        if "Uncaught" in line or "TypeError" in line or "ReferenceError" in line
    ]
    assert not errors, errors
    image = imread(shot)[..., :3]
    red_minus_blue = image[..., 0] - image[..., 2]
    warm = red_minus_blue > 0.15  # the truss and the tug
    grey = (red_minus_blue > -0.12) & (red_minus_blue < 0.05)
    assert warm.sum() > 500, f"{warm.sum()} truss pixels"  # a 30 m truss seen from 70 m: thousands
    assert grey.mean() > 0.5  # and it is the scene on its background, not a page of colour


@pytest.mark.parametrize(
    "arguments, message",
    [
        (["--out", "{tmp}"], "is a folder"),
        (["--deflection-scale", "inf", "--out", "{tmp}/a.html"], "--deflection-scale"),
        (["--truss", "8", "--out", "{tmp}/a.html"], "--truss: must be in 0..7"),
        (["paper-orbit", "--out", "{tmp}/a.html"], "needs a scenario with a truss"),
    ],
)
def test_bad_animate_input_exits_2_before_simulating(tmp_path, capsys, arguments, message):
    """One line naming the fault, exit 2, nothing written."""
    code = main(["animate", *[a.format(tmp=tmp_path) for a in arguments]])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []
