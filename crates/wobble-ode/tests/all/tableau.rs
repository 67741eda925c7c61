//! Order conditions of the Butcher tableaux, checked numerically for every rooted tree.
//!
//! Expected values: a Runge–Kutta method has order p iff Σ b_i Φ_i(t) = 1/γ(t) for every
//! rooted tree t with |t| ≤ p (Butcher; HNW I, Theorem II.2.13). An embedded estimator
//! e = b − b̂ with b̂ of order q must satisfy Σ e_i Φ_i(t) = 0 for |t| ≤ q.

use wobble_ode::{Method, Tableau};

/// A rooted tree: its order, its γ, and its children (indices into the tree list).
struct Tree {
    order: usize,
    gamma: f64,
    children: Vec<usize>,
}

/// All rooted trees up to `max_order` (1, 1, 2, 4, 9, 20, 48, 115 of orders 1..8).
fn trees(max_order: usize) -> Vec<Tree> {
    let mut all: Vec<Tree> = vec![Tree {
        order: 1,
        gamma: 1.0,
        children: vec![],
    }];
    for n in 2..=max_order {
        // multisets of existing trees (non-decreasing indices) with total order n − 1
        let mut found = Vec::new();
        fn rec(
            all: &[Tree],
            start: usize,
            left: usize,
            cur: &mut Vec<usize>,
            out: &mut Vec<Vec<usize>>,
        ) {
            if left == 0 {
                out.push(cur.clone());
                return;
            }
            for i in start..all.len() {
                if all[i].order <= left {
                    cur.push(i);
                    rec(all, i, left - all[i].order, cur, out);
                    cur.pop();
                }
            }
        }
        rec(&all, 0, n - 1, &mut Vec::new(), &mut found);
        for ch in found {
            let gamma = n as f64 * ch.iter().map(|&c| all[c].gamma).product::<f64>();
            all.push(Tree {
                order: n,
                gamma,
                children: ch,
            });
        }
    }
    all
}

/// Stage vectors Φ(t)_i = Π_children (A Φ(u))_i, for stages `0..s`.
fn stage_weights(tab: &Tableau, all: &[Tree], s: usize) -> Vec<Vec<f64>> {
    let mut phi: Vec<Vec<f64>> = Vec::with_capacity(all.len());
    for t in all {
        let mut v = vec![1.0; s];
        for &c in &t.children {
            for (i, vi) in v.iter_mut().enumerate() {
                let ai: f64 = tab.a[i].iter().zip(&phi[c]).map(|(a, p)| a * p).sum();
                *vi *= ai;
            }
        }
        phi.push(v);
    }
    phi
}

fn check(method: Method, n_trees_expected: usize) {
    let tab = method.tableau().expect("an explicit method");
    let s = tab.b.len();
    let all = trees(tab.order);
    assert_eq!(all.len(), n_trees_expected);
    // Row sums c_i = Σ_j a_ij for every stage (including FSAL and dense stages).
    for (i, row) in tab.a.iter().enumerate() {
        let sum: f64 = row.iter().sum();
        assert!(
            (sum - tab.c[i]).abs() < 1e-14,
            "{method:?} row {i}: {sum} vs {}",
            tab.c[i]
        );
    }
    // FSAL row equals b.
    assert_eq!(tab.a[s], tab.b);
    let phi = stage_weights(tab, &all, s + 1);
    let mut worst: f64 = 0.0;
    for (t, ph) in all.iter().zip(&phi) {
        let w: f64 = tab.b.iter().zip(ph).map(|(b, p)| b * p).sum();
        let dev = (w - 1.0 / t.gamma).abs() * t.gamma;
        worst = worst.max(dev);
        assert!(
            dev < 1e-12,
            "{method:?}: tree of order {} violates: {w} vs {}",
            t.order,
            1.0 / t.gamma
        );
    }
    // The method is not of order p + 1: some tree of order p + 1 fails.
    let all1 = trees(tab.order + 1);
    let phi1 = stage_weights(tab, &all1, s + 1);
    let fails = all1
        .iter()
        .zip(&phi1)
        .filter(|(t, _)| t.order == tab.order + 1)
        .any(|(t, ph)| {
            let w: f64 = tab.b.iter().zip(ph).map(|(b, p)| b * p).sum();
            (w - 1.0 / t.gamma).abs() * t.gamma > 1e-8
        });
    assert!(fails, "{method:?} would be of order {}", tab.order + 1);
    for &(q, e) in tab.errors {
        for (t, ph) in all.iter().zip(&phi).filter(|(t, _)| t.order <= q) {
            let w: f64 = e.iter().zip(ph).map(|(e, p)| e * p).sum();
            assert!(
                w.abs() < 1e-12,
                "{method:?}: estimator of order {q}, tree of order {}: {w}",
                t.order
            );
        }
    }
    println!(
        "{method:?}: {} trees, worst relative deviation {worst:e}",
        all.len()
    );
}

#[test]
fn dopri5_is_order_5_with_order_4_estimator() {
    // 1 + 1 + 2 + 4 + 9 = 17 trees up to order 5.
    check(Method::Dopri5, 17);
}

#[test]
fn dop853_is_order_8_with_order_5_and_3_estimators() {
    // 1 + 1 + 2 + 4 + 9 + 20 + 48 + 115 = 200 trees up to order 8.
    check(Method::Dop853, 200);
}
