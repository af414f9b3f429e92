//! How much of the kernel graph an analysis builds: a budget of configurations, and the rule
//! that drops a graph growing far beyond what its level needed (BurrTools' high-level burrs,
//! whose pieces wander once the lock opens, have kernel graphs that dwarf their levels).

/// When a kernel graph is not worth building ([`crate::SolverOptions::kernel_growth`]): once the first
/// removal is met with n configurations created, the graph may grow to max(`factor`·n,
/// `floor`) configurations, no further.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KernelGrowth {
    /// How many times the configurations the level needed.
    pub factor: usize,
    /// The fewest configurations allowed whatever the level needed: below this a kernel graph
    /// costs milliseconds.
    pub floor: usize,
}

impl KernelGrowth {
    /// What `analyze` uses unless the graph is asked for: 4 times what the level needed, at
    /// least 10000 configurations.
    pub const DEFAULT: KernelGrowth = KernelGrowth { factor: 4, floor: 10_000 };

    /// The most configurations a graph whose first removal came with `at_level` may have.
    pub fn limit(self, at_level: usize) -> usize {
        at_level.saturating_mul(self.factor).max(self.floor)
    }
}

/// How much of the kernel graph an analysis builds, as `analyze --kernel-budget` and Python's
/// `analyze(kernel_budget=)` say it: a number of configurations, the whole graph (`max`), or
/// `auto`: [`AUTO_KERNEL_BUDGET`] with [`KernelGrowth::DEFAULT`] unless the graph itself is asked
/// for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelBudget {
    /// At most this many configurations (`None`: the whole graph).
    Limit(Option<usize>),
    /// [`AUTO_KERNEL_BUDGET`], and the graph dropped when it grows far beyond its level.
    Auto,
}

/// The kernel budget of [`KernelBudget::Auto`].
pub const AUTO_KERNEL_BUDGET: usize = 200_000;

impl KernelBudget {
    /// [`crate::SolverOptions::kernel_budget`] and [`crate::SolverOptions::kernel_growth`]; `asked` when the
    /// graph itself is wanted (graph files), so that only the budget counts.
    pub fn solver(self, asked: bool) -> (Option<usize>, Option<KernelGrowth>) {
        match self {
            KernelBudget::Limit(limit) => (limit, None),
            KernelBudget::Auto if asked => (Some(AUTO_KERNEL_BUDGET), None),
            KernelBudget::Auto => (Some(AUTO_KERNEL_BUDGET), Some(KernelGrowth::DEFAULT)),
        }
    }
}

impl std::str::FromStr for KernelBudget {
    type Err = String;

    /// `max`, `auto` or a number of configurations.
    fn from_str(s: &str) -> Result<KernelBudget, String> {
        match s.trim() {
            m if m.eq_ignore_ascii_case("max") => Ok(KernelBudget::Limit(None)),
            a if a.eq_ignore_ascii_case("auto") => Ok(KernelBudget::Auto),
            n => n.parse::<usize>().map(|n| KernelBudget::Limit(Some(n))).map_err(|_| {
                format!("{s:?}: give a number of configurations, max to build the kernel graph whole, or auto")
            }),
        }
    }
}
