"""The simulator's MCAP log read back with the official `mcap` Python package (issue 7).

Runs the shipped detumble-3u scenario for 120 s through the `adcs-sim` CLI (built by cargo), then checks
the channels, the message counts and one value against the scenario (the initial rate, 49.68 deg/s).
"""

from __future__ import annotations

import json
import pathlib
import subprocess

import pytest

mcap_reader = pytest.importorskip("mcap.reader")

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def log_path(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("mcap") / "detumble.mcap"
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "adcs-sim", "--bin", "adcs-sim", "--",
         "run", "scenarios/detumble-3u.toml", "--duration", "120", "--out", str(out)],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    return out


def test_channels_counts_and_a_value(log_path: pathlib.Path) -> None:
    with log_path.open("rb") as f:
        reader = mcap_reader.make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        topics = {c.topic for c in summary.channels.values()}
        assert topics == {"/truth/attitude", "/fsw/estimate", "/sensors", "/fsw/command",
                          "/environment", "/fsw/mode", "/tf"}
        # 1 Hz log for 120 s on each of the 7 channels.
        assert summary.statistics is not None
        assert summary.statistics.message_count == 7 * 120
        for c in summary.channels.values():
            assert summary.statistics.channel_message_counts[c.id] == 120
            schema = summary.schemas[c.schema_id]
            assert schema.encoding == "jsonschema" and c.message_encoding == "json"
        first = None
        for _schema, channel, message in reader.iter_messages(topics=["/truth/attitude"]):
            first = json.loads(message.data)
            break
    assert first is not None
    # The scenario's initial rate: |(30, 28, 28)| deg/s.
    assert abs(first["rate_deg_s"] - (30**2 + 28**2 + 28**2) ** 0.5) < 1e-9
    assert abs(sum(x * x for x in first["q_ib_wxyz"]) - 1.0) < 1e-12
