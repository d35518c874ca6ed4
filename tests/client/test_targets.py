"""Target strings: the embedded simulator by name, or a controller on TCP."""

from __future__ import annotations

import pytest

from lite6cli.client.targets import parse_target
from lite6cli.errors import BadInput


@pytest.mark.parametrize("text,expected", [
    ("sim", "sim://default"), ("sim://left", "sim://left"), ("tcp://10.0.0.5", "tcp://10.0.0.5:502"),
    ("tcp://localhost:10502", "tcp://localhost:10502"), ("192.168.1.7", "tcp://192.168.1.7:502"),
    ("192.168.1.7:10502", "tcp://192.168.1.7:10502")])
def test_targets(text, expected):
    assert str(parse_target(text)) == expected


@pytest.mark.parametrize("text", ["tcp://", "tcp://h:port", "tcp://h:70000", "ftp://h", "sim://../x"])
def test_bad_targets(text):
    with pytest.raises(BadInput):
        parse_target(text)
