import pytest

from physics.design import reference_design


@pytest.fixture
def ref():
    """A fresh copy of the shipped reference design."""
    return reference_design()


@pytest.fixture(scope="session")
def campaign_run(tmp_path_factory):
    """A tiny campaign (the shipped 'located' one with --quick budgets, about 1-2 minutes), run once
    per test session and shared by the campaign and report tests: its ``CampaignResult``."""
    from optimize.campaign import run_campaign
    return run_campaign("located", out=tmp_path_factory.mktemp("campaign") / "run", quick=True, progress=False)
