"""Pictures as arrays: the same pixels as the PNGs the CLI writes."""
import numpy as np
import pytest

import carom
from conftest import THREE_CUSHION, read_png

pytestmark = pytest.mark.skipif(not carom.HAVE_RENDER, reason="carom was built without the renderer")


def test_diagram_equals_the_cli_png(cli, tmp_path, three_cushion):
    cli("diagram", THREE_CUSHION, "-o", tmp_path / "d.png", "--width", 480)
    img = carom.simulate(three_cushion).diagram(width=480)
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3 and img.shape[1] == 480
    assert np.array_equal(img, read_png(tmp_path / "d.png"))


def test_sheet_equals_the_cli_png(cli, tmp_path, three_cushion):
    cli("sheet", THREE_CUSHION, "-o", tmp_path / "s.png", "--grid", "2x2", "--tile-width", 160, "--events")
    img = carom.simulate(three_cushion).sheet(grid=(2, 2), tile_width=160, events=True)
    assert np.array_equal(img, read_png(tmp_path / "s.png"))


def test_frame_equals_the_cli_render(cli, tmp_path, three_cushion):
    scene = three_cushion.with_frames(until=0.5)
    scene.save(tmp_path / "short.json")
    cli("render", tmp_path / "short.json", "--out", tmp_path / "frames", "--fps", 10, "--size", "320x160")
    frames = sorted((tmp_path / "frames").glob("*.png"))
    assert len(frames) == 6
    sim = carom.simulate(scene)
    img = sim.frame(0.3, size=(320, 160), fps=10)
    assert img.shape == (160, 320, 3)
    assert np.array_equal(img, read_png(frames[3]))


def test_png_writing_and_jupyter(tmp_path, three_cushion):
    sim = carom.simulate(three_cushion)
    png = sim._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    (tmp_path / "r.png").write_bytes(png)
    assert read_png(tmp_path / "r.png").shape[1] == 900
    img = np.zeros((20, 30, 4), dtype=np.uint8)
    img[..., 0] = np.arange(30, dtype=np.uint8)
    img[5, 7] = (1, 2, 3, 4)
    carom.write_png(tmp_path / "a.png", img)
    assert np.array_equal(read_png(tmp_path / "a.png"), img[..., :3])
    with pytest.raises(ValueError, match=r"^image: "):
        carom.encode_png(np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match=r"^labels: "):
        sim.diagram(labels="all")
