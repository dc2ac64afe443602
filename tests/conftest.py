import pytest

from webgear.physics.design import reference_design


@pytest.fixture
def ref():
    """A fresh copy of the shipped reference design."""
    return reference_design()


@pytest.fixture(scope="session")
def campaign_run(tmp_path_factory):
    """One tiny campaign shared by every test that needs a run folder: the shipped located
    campaign with its --quick budget, from the shipped response surrogate (about a minute on 2
    cores: the baseline and two candidates verified on the full model at 3 band points), run once per
    test session and shared by the campaign and the report tests: its ``CampaignResult``."""
    import webgear
    return webgear.campaign("located", out=tmp_path_factory.mktemp("campaign") / "run", quick=True, progress=False)
