//! What each rule pays: a model built with every rule, then without each one.

use std::fmt;

use super::graph::Graph;
use super::ops::OpCounts;
use super::rules::{Rule, Rules};

/// The cost of one model built with every rule, with none, and with all
/// but one rule in turn.
#[derive(Clone, Debug)]
pub struct Ablation {
    pub all: OpCounts,
    pub none: OpCounts,
    /// In [`Rule::ALL`] order.
    pub rules: Vec<RuleEffect>,
}

/// One rule's share of an [`Ablation`].
#[derive(Clone, Copy, Debug)]
pub struct RuleEffect {
    pub rule: Rule,
    /// Times it fired with every rule on.
    pub hits: u64,
    /// The costs with every rule but this one.
    pub without: OpCounts,
}

impl RuleEffect {
    /// Operations the rule saves (negative: it costs).
    pub fn saves(&self, all: &OpCounts) -> isize {
        self.without.operations() as isize - all.operations() as isize
    }
}

/// Builds the model `build` declares (its inputs and outputs) in graphs
/// with different rule sets and counts the reachable operations of each.
pub fn ablation(build: impl Fn(&Graph)) -> Ablation {
    let counts = |rules: Rules| {
        let graph = Graph::with_rules(rules);
        build(&graph);
        (graph.dag().op_counts(), graph.rule_hits())
    };
    let (all, hits) = counts(Rules::all());
    let rules = Rule::ALL
        .iter()
        .map(|&rule| RuleEffect {
            rule,
            hits: hits.get(rule),
            without: counts(Rules::all().without(rule)).0,
        })
        .collect();
    Ablation {
        all,
        none: counts(Rules::none()).0,
        rules,
    }
}

impl fmt::Display for Ablation {
    /// One line per rule: its hits, and what turning it off adds (positive:
    /// the rule pays).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "all rules:\n{}no rules:\n{}", self.all, self.none)?;
        writeln!(
            f,
            "{:<13} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
            "without", "hits", "+ops", "+mul", "+add", "+div", "+neg", "+sqrt"
        )?;
        let diff = |a: usize, b: usize| a as isize - b as isize;
        for e in &self.rules {
            let (w, a) = (&e.without, &self.all);
            writeln!(
                f,
                "{:<13} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
                e.rule.to_string(),
                e.hits,
                e.saves(a),
                diff(w.multiplications, a.multiplications),
                diff(w.additions, a.additions),
                diff(w.divisions, a.divisions),
                diff(w.negations, a.negations),
                diff(w.square_roots, a.square_roots),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::testing::{LEG_INPUTS, legs};

    fn leg_model(g: &Graph) {
        let x: Vec<_> = (0..LEG_INPUTS).map(|i| g.input(&format!("x{i}"))).collect();
        for (i, out) in legs(&x).into_iter().enumerate() {
            g.output(&format!("y{i}"), out);
        }
    }

    #[test]
    fn rules_pay_on_a_folded_leg_model() {
        let report = ablation(leg_model);
        eprintln!("{report}");
        assert!(report.all.operations() < report.none.operations());
        for effect in &report.rules {
            // A rule that never fired cannot have changed the graph.
            if effect.hits == 0 {
                assert_eq!(effect.without, report.all, "{}", effect.rule);
            }
        }
        // The zero rules are what customised symbolic is about: without
        // `x·0 → 0` the folded zeros of the geometry stay in the graph.
        let mul_zero = &report.rules[Rule::MulZero as usize];
        assert!(mul_zero.saves(&report.all) > 0);
    }
}
