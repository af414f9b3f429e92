//! The mix of trials in [`design`](crate::design): a new construction, or a kick of the best
//! puzzle so far (iterated local search). Which pays depends on the shape: on the 5×5×5 cube at
//! level 20 kicks find what new constructions do not, on the Squirrel at K3 L13 only new
//! constructions climb (kicks there took half the trials and the level fell from 13 to 10 in
//! 60 s). So each kind gets a share of the work by what it has gained per unit of work, a
//! two-armed bandit in the manner of probability matching.
//!
//! Work is counted in candidate evaluations, not seconds, so the choice, and hence the puzzle,
//! depends on the seed alone and not on the machine's speed or load. A trial's gain is how many
//! levels the best puzzle rose during it (the construction and the Modify rounds after it, or
//! the kick and its rounds); the first puzzle found gains nothing, since kicks cannot start
//! before it. Each arm starts with one level of credit, so an arm that has not been tried looks
//! good; with no gains at all, the two end up with equal work. Neither gets less than
//! [`MIN_SHARE`] of it: a shape's early levels come from constructions and the late ones may
//! come from kicks, and an arm that is never tried can never show it.

/// The least share of the work each kind of trial keeps.
pub(crate) const MIN_SHARE: f64 = 0.2;

/// The kinds of trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Trial {
    /// A new construction, then Modify rounds from it.
    Construct,
    /// A kick of the best so far, then Modify rounds from it.
    Kick,
}

/// Work spent and levels gained by each kind of trial.
#[derive(Clone, Debug, Default)]
pub(crate) struct TrialMix {
    /// Evaluations spent by constructions and by kicks.
    spent: [u64; 2],
    /// Levels gained by constructions and by kicks.
    gained: [u64; 2],
}

impl TrialMix {
    /// The next kind of trial, given whether there is a best puzzle to kick.
    pub(crate) fn next(&self, can_kick: bool) -> Trial {
        if !can_kick {
            return Trial::Construct;
        }
        let rate = |arm: usize| (self.gained[arm] + 1) as f64 / (self.spent[arm] + 1) as f64;
        let (construct, kick) = (rate(0), rate(1));
        let share = (kick / (construct + kick)).clamp(MIN_SHARE, 1.0 - MIN_SHARE);
        let total = (self.spent[0] + self.spent[1]) as f64;
        if (self.spent[1] as f64) < share * total { Trial::Kick } else { Trial::Construct }
    }

    /// Records a trial of kind `trial` that spent `evaluations` and took the best level from
    /// `before` to `after` (0: no puzzle yet; the first puzzle gains nothing).
    pub(crate) fn record(&mut self, trial: Trial, evaluations: u64, before: usize, after: usize) {
        let arm = trial as usize;
        self.spent[arm] += evaluations;
        self.gained[arm] += if before == 0 { 0 } else { after.saturating_sub(before) as u64 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `trials` trials where constructions cost `costs.0` and gain every `every.0`-th time
    /// (never when 0), and the same for kicks; returns the kicks' share of the work.
    fn kick_share(trials: usize, costs: (u64, u64), every: (usize, usize)) -> f64 {
        let mut mix = TrialMix::default();
        let mut counts = [0usize; 2];
        for t in 0..trials {
            let trial = mix.next(t > 0);
            let arm = trial as usize;
            counts[arm] += 1;
            let (cost, each) = if arm == 0 { (costs.0, every.0) } else { (costs.1, every.1) };
            let gain = usize::from(each > 0 && counts[arm] % each == 0);
            mix.record(trial, cost, 1, 1 + gain);
        }
        mix.spent[1] as f64 / (mix.spent[0] + mix.spent[1]) as f64
    }

    #[test]
    fn the_first_trial_constructs_and_the_second_kicks() {
        let mut mix = TrialMix::default();
        assert_eq!(mix.next(false), Trial::Construct);
        assert_eq!(mix.next(true), Trial::Construct);
        mix.record(Trial::Construct, 500, 0, 6);
        assert_eq!(mix.next(false), Trial::Construct);
        assert_eq!(mix.next(true), Trial::Kick);
    }

    #[test]
    fn without_gains_the_work_is_split_evenly_whatever_a_trial_costs() {
        for costs in [(100, 100), (100, 300), (500, 50)] {
            let share = kick_share(4000, costs, (0, 0));
            assert!((share - 0.5).abs() < 0.05, "{costs:?}: kicks took {share}");
        }
    }

    #[test]
    fn the_arm_that_gains_gets_more_work_but_the_other_keeps_its_floor() {
        let kicks_pay = kick_share(4000, (100, 100), (0, 3));
        let constructions_pay = kick_share(4000, (100, 100), (3, 0));
        assert!((0.7..=1.0 - MIN_SHARE + 0.01).contains(&kicks_pay), "{kicks_pay}");
        assert!((MIN_SHARE - 0.01..0.3).contains(&constructions_pay), "{constructions_pay}");
    }
}
