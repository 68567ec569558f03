"""The README's main job (`python -m hipex_ros.demo`) on the bundled vehicle."""

import pandas as pd

from conftest import use_private_domain
from hipex_ros.demo import main


def test_demo_writes_its_tables_and_answers_every_bag_message(tmp_path, capsys, monkeypatch):
    """Exit 0; the batch table has 41 points x 16 alpha rows; all 300 bag states answered."""
    use_private_domain(monkeypatch)
    assert main(["--out", str(tmp_path), "--rate", "50"]) == 0
    out = capsys.readouterr().out
    table = pd.read_csv(tmp_path / "run_q60kPa_tangent_wedge.csv")
    assert len(table) == 41 * 16 and (tmp_path / "run_q60kPa_tangent_wedge.png").exists()
    assert "300 flight states replayed, 300 coefficient sets received" in out
