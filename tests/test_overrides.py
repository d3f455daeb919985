"""prr-run's own override check on sweep syntax it expands itself (no Hydra running yet)."""

from prr_experiments.overrides import check_overrides


def test_a_glob_of_a_group_is_checked_against_the_options_it_matches():
    assert check_overrides(["controller=glob(adaptive*)", "controller.K_r=5"]) is None
    problem = check_overrides(["controller=glob(p*)", "controller.Gamma=1"])
    assert problem.startswith("controller.Gamma is not a key of controller 'pd'")
    # Plain adaptive has no Gamma: refused for the options the glob matches.
    problem = check_overrides(["controller=glob(adaptive*)", "controller.Gamma=0.5"])
    assert problem.startswith("controller.Gamma is not a key of controller 'adaptive'")
    assert "In a sweep over controller=adaptive,adaptive_matched" in problem
    assert check_overrides(["controller=glob(*,exclude=[pd])", "controller.K_r=5"]) is None


def test_ranges_and_choices_are_checked_like_lists():
    ok = ["controller.K_r=range(10,60)", "sim.control_rate=choice(5e3,1e4)"]
    assert check_overrides(ok) is None
    problem = check_overrides(["controller.Kr=range(10,60)"])
    assert problem.startswith("controller.Kr is not a key of controller 'as'")
