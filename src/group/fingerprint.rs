//! Cheap isomorphism invariants of a subgroup: the fingerprint that matching compares before an
//! alignment proves an isomorphism (docs/design.md §4).

use super::{Element, Group, IDENTITY, Partition, Subgroup};
use serde::Serialize;

/// Order, element-order histogram, abelian invariants of H/H', centre order, derived-subgroup
/// order and number of conjugacy classes.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Fingerprint {
    /// |H|, the subgroup's order.
    pub order: usize,
    /// (element order, how many elements have it), by increasing order.
    pub element_orders: Vec<(u32, usize)>,
    /// Prime-power orders of the cyclic factors of H/H', ascending (GAP's `AbelianInvariants`).
    pub abelian_invariants: Vec<u64>,
    /// The order of the centre Z(H).
    pub centre: usize,
    /// The order of the derived subgroup H′.
    pub derived: usize,
    /// The number of conjugacy classes of H.
    pub classes: usize,
}

impl Fingerprint {
    /// The fingerprint of a subgroup of `group`.
    pub fn of(group: &Group, h: &Subgroup) -> Fingerprint {
        let conjugators = Conjugators::new(group, h);
        let classes = conjugators.classes(group.order());
        let class_count = count_classes_in(&classes, h);
        let centre = h.elements.iter().filter(|&&x| conjugators.fixes(x)).count();
        let derived = derived_subgroup(group, h, &conjugators);
        Fingerprint {
            order: h.order(),
            element_orders: order_histogram(group, &h.elements),
            abelian_invariants: abelian_invariants(group, h, &derived),
            centre,
            derived: derived.order(),
            classes: class_count,
        }
    }
}

/// Conjugation by each generator of H, as permutations of the whole group: x ↦ h·x·h⁻¹.
struct Conjugators {
    perms: Vec<Vec<Element>>,
}

impl Conjugators {
    fn new(group: &Group, h: &Subgroup) -> Self {
        let perms = h
            .generators
            .iter()
            .map(|&g| {
                let left = group.left_permutation(g);
                let right_inv = group.right_permutation(group.inverse(g));
                right_inv.iter().map(|&y| left[y as usize]).collect()
            })
            .collect();
        Conjugators { perms }
    }

    fn classes(&self, n: usize) -> Partition {
        Partition::orbits(n, &self.perms)
    }

    fn fixes(&self, x: Element) -> bool {
        self.perms.iter().all(|p| p[x as usize] == x)
    }

    fn apply(&self, i: usize, x: Element) -> Element {
        self.perms[i][x as usize]
    }
}

fn count_classes_in(classes: &Partition, h: &Subgroup) -> usize {
    let mut seen = vec![false; classes.classes];
    let mut count = 0;
    for &x in &h.elements {
        let c = classes.class_of[x as usize] as usize;
        if !seen[c] {
            seen[c] = true;
            count += 1;
        }
    }
    count
}

/// Orders of the given elements, walking each cyclic subgroup once: x^j has order k/gcd(j, k).
fn order_histogram(group: &Group, elements: &[Element]) -> Vec<(u32, usize)> {
    let mut order_of = vec![0u32; group.order()];
    let mut powers = Vec::new();
    for &x in elements {
        if order_of[x as usize] != 0 {
            continue;
        }
        let w = group.word(x).0;
        powers.clear();
        let mut y = x;
        powers.push(y);
        while y != IDENTITY {
            y = group.walk(y, &w);
            powers.push(y);
        }
        let k = powers.len() as u32;
        for (j, &z) in powers.iter().enumerate() {
            order_of[z as usize] = k / gcd(j as u32 + 1, k);
        }
    }
    let mut histogram = std::collections::BTreeMap::new();
    for &x in elements {
        *histogram.entry(order_of[x as usize]).or_insert(0usize) += 1;
    }
    histogram.into_iter().collect()
}

fn gcd(mut a: u32, mut b: u32) -> u32 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// H' as the normal closure in H of the commutators of H's generators.
fn derived_subgroup(group: &Group, h: &Subgroup, conjugators: &Conjugators) -> Subgroup {
    let mut seeds = Vec::new();
    for (i, &x) in h.generators.iter().enumerate() {
        for &y in &h.generators[i + 1..] {
            let xy = group.mul(x, y);
            let yx = group.mul(y, x);
            let commutator = group.mul(xy, group.inverse(yx));
            if commutator != IDENTITY && !seeds.contains(&commutator) {
                seeds.push(commutator);
            }
        }
    }
    normal_closure(group, conjugators, seeds)
}

/// The smallest subgroup holding the seeds and closed under the conjugators.
fn normal_closure(group: &Group, conjugators: &Conjugators, mut seeds: Vec<Element>) -> Subgroup {
    let mut n = group.subgroup(&seeds);
    let mut i = 0;
    while i < seeds.len() {
        let mut grown = false;
        for c in 0..conjugators.perms.len() {
            let y = conjugators.apply(c, seeds[i]);
            if !n.contains(y) {
                seeds.push(y);
                grown = true;
            }
        }
        if grown {
            n = group.subgroup(&seeds);
        }
        i += 1;
    }
    n
}

/// Abelian invariants of H/N for a normal subgroup N of H, from the orders of the cosets.
fn abelian_invariants(group: &Group, h: &Subgroup, n: &Subgroup) -> Vec<u64> {
    let cosets = group.left_cosets(n);
    let mut done = vec![false; cosets.classes];
    let mut orders = Vec::new();
    for &x in &h.elements {
        let c = cosets.class_of[x as usize] as usize;
        if done[c] {
            continue;
        }
        done[c] = true;
        let w = group.word(x).0;
        let mut k = 1u64;
        let mut y = x;
        while !n.contains(y) {
            y = group.walk(y, &w);
            k += 1;
        }
        orders.push(k);
    }
    invariants_from_orders(&orders)
}

/// The cyclic prime-power factors of a finite abelian group, from the orders of all its elements.
pub fn invariants_from_orders(orders: &[u64]) -> Vec<u64> {
    let size = orders.len() as u64;
    let mut factors = Vec::new();
    for p in prime_factors(size) {
        // ranks[k] = log_p #{x : x^(p^k) = 1}, growing until it covers the Sylow p-subgroup
        let sylow = p_part(size, p);
        let mut ranks = vec![0u32];
        let mut pk = 1u64;
        loop {
            pk *= p;
            let count = orders.iter().filter(|&&o| pk.is_multiple_of(o)).count() as u64;
            ranks.push(log(p, count));
            if count == sylow {
                break;
            }
        }
        // at_least[k] = number of cyclic factors of order ≥ p^k
        let at_least: Vec<u32> = ranks.windows(2).map(|w| w[1] - w[0]).collect();
        for k in 0..at_least.len() {
            let exactly = at_least[k] - at_least.get(k + 1).copied().unwrap_or(0);
            for _ in 0..exactly {
                factors.push(p.pow(k as u32 + 1));
            }
        }
    }
    factors.sort_unstable();
    factors
}

fn p_part(mut n: u64, p: u64) -> u64 {
    let mut part = 1;
    while n.is_multiple_of(p) {
        n /= p;
        part *= p;
    }
    part
}

fn log(p: u64, mut n: u64) -> u32 {
    let mut e = 0;
    while n > 1 {
        n /= p;
        e += 1;
    }
    e
}

fn prime_factors(mut n: u64) -> Vec<u64> {
    let mut primes = Vec::new();
    let mut d = 2;
    while d * d <= n {
        if n.is_multiple_of(d) {
            primes.push(d);
            while n.is_multiple_of(d) {
                n /= d;
            }
        }
        d += 1;
    }
    if n > 1 {
        primes.push(n);
    }
    primes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Element orders of Z/m1 × … × Z/mk, computed directly.
    fn orders_of_product(moduli: &[u64]) -> Vec<u64> {
        let mut orders = vec![1u64];
        for &m in moduli {
            let mut next = Vec::new();
            for &o in &orders {
                for j in 0..m {
                    let oj = m / gcd64(j, m);
                    next.push(lcm(o, oj));
                }
            }
            orders = next;
        }
        orders
    }

    fn gcd64(a: u64, b: u64) -> u64 {
        if b == 0 { a } else { gcd64(b, a % b) }
    }

    fn lcm(a: u64, b: u64) -> u64 {
        a / gcd64(a, b) * b
    }

    #[test]
    fn invariants_recover_products_of_cyclic_groups() {
        let cases: &[(&[u64], &[u64])] = &[
            (&[], &[]),
            (&[6], &[2, 3]),
            (&[2, 2], &[2, 2]),
            (&[4, 2], &[2, 4]),
            (&[8], &[8]),
            (&[12, 6], &[2, 3, 3, 4]),
            (&[2, 2, 31], &[2, 2, 31]),
            (&[120], &[3, 5, 8]),
            (&[9, 3, 3], &[3, 3, 9]),
        ];
        for (moduli, expected) in cases {
            assert_eq!(
                invariants_from_orders(&orders_of_product(moduli)),
                expected.to_vec(),
                "{moduli:?}"
            );
        }
    }
}
