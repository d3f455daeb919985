from prr_experiments.tuning.sampling import session_seed


def test_a_new_study_keeps_its_seed_and_each_resume_gets_its_own():
    assert session_seed(7, 0) == 7
    seeds = [session_seed(7, n) for n in (3, 5, 150)]
    assert len(set(seeds)) == 3 and 7 not in seeds
    assert seeds == [session_seed(7, n) for n in (3, 5, 150)]  # reproducible
    assert session_seed(8, 3) != session_seed(7, 3)
