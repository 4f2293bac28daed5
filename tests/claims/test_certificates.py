"""Every committed certificate of ``proofs/certificates/`` passes the independent checker
(``exactstreet.checker``, standard library only) with the verdict its instance's verdict JSON
records (``python3 -m proofs.make_certificates`` writes them)."""

import json

import pytest

from ._common import INSTANCES, PROOFS

pytestmark = pytest.mark.claims

CERTS = sorted((PROOFS / "certificates").glob("*.cert.json"))


@pytest.mark.parametrize("path", CERTS, ids=[p.name for p in CERTS])
def test_certificate_checks(path):
    checker = pytest.importorskip("exactstreet.checker")
    result = checker.check_file(str(path))
    assert result.valid, result.failing_step
    name = path.name.removesuffix(".cert.json")
    claim, status = next((json.loads(v.read_text())["claim"], json.loads(v.read_text())["status"])
                         for v in INSTANCES.glob("*.verdict.json")
                         if v.name.removesuffix(".verdict.json") == name)
    assert (claim, status) in result.verdicts


def test_every_refutation_has_a_certificate_or_says_why():
    """A committed refutation without a certificate must be of a claim the checker cannot
    re-derive (the certified expectation)."""
    from exactstreet.certificates.certificate import CERTIFIABLE

    for v in INSTANCES.glob("*.verdict.json"):
        rec = json.loads(v.read_text())
        name = v.name.removesuffix(".verdict.json")
        has = (PROOFS / "certificates" / f"{name}.cert.json").exists()
        assert has or rec["claim"] not in CERTIFIABLE, name
