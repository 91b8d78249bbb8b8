use super::*;
use crate::fem::grid::grid;

/// A flat element on the rectangle [x0, x1] × [y0, y1] at z, nodes at the midpoints.
fn flat(x: [f64; 2], y: [f64; 2], z: f64) -> [[f64; 3]; 9] {
    NODE_PARENT.map(|[a, b]| [lerp(x, a), lerp(y, b), z])
}

#[test]
fn shape_functions_sum_to_one_and_interpolate_nodes() {
    for (a, &[xi, eta]) in NODE_PARENT.iter().enumerate() {
        let n = shape9(xi, eta);
        for (b, v) in n.iter().enumerate() {
            assert_eq!(*v, if a == b { 1.0 } else { 0.0 }, "N{b} at node {a}");
        }
    }
    for &(xi, eta) in &[(0.3, -0.7), (-0.9, 0.2), (0.55, 0.55)] {
        let n = shape9(xi, eta);
        let (dx, dy) = shape9_derivatives(xi, eta);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(dx.iter().sum::<f64>().abs() < 1e-14 && dy.iter().sum::<f64>().abs() < 1e-14);
        // Quadratic completeness: Σ Nₐ ξₐ² = ξ², Σ Nₐ ξₐ ηₐ = ξη.
        let sq: f64 = n.iter().zip(&NODE_PARENT).map(|(v, p)| v * p[0] * p[0]).sum();
        let mixed: f64 = n.iter().zip(&NODE_PARENT).map(|(v, p)| v * p[0] * p[1]).sum();
        assert!((sq - xi * xi).abs() < 1e-15 && (mixed - xi * eta).abs() < 1e-15);
        // Derivatives against central differences (step 1e-6: error ~1e-12 for quadratics).
        let h = 1e-6;
        let (np, nm) = (shape9(xi + h, eta), shape9(xi - h, eta));
        let (mp, mm) = (shape9(xi, eta + h), shape9(xi, eta - h));
        for a in 0..9 {
            assert!((dx[a] - (np[a] - nm[a]) / (2.0 * h)).abs() < 1e-8);
            assert!((dy[a] - (mp[a] - mm[a]) / (2.0 * h)).abs() < 1e-8);
        }
    }
}

#[test]
fn geometry_of_a_flat_element() {
    let coords = flat([1.0, 4.0], [-1.0, 1.0], 2.5);
    let p = surface_point(&coords, 0.5, -0.5);
    // x = 2.5 + 1.5ξ, y = η: J = 1.5·1 exactly, normal +z.
    assert_eq!(p.position, [3.25, -0.5, 2.5]);
    assert!((p.jacobian - 1.5).abs() < 1e-15);
    assert_eq!(p.normal, [0.0, 0.0, 1.0]);
    let (s, d) = parent_coordinates(&coords, [1.75, 0.25, 3.0]).unwrap();
    assert!((s[0] + 0.5).abs() < 1e-12 && (s[1] - 0.25).abs() < 1e-12 && (d - 0.5).abs() < 1e-12);
    assert!(parent_coordinates(&coords, [5.0, 0.0, 2.5]).is_none());
}

/// Abramowitz & Stegun, Table 25.4 (positive abscissae and their weights).
#[test]
fn gauss_rules_match_tables() {
    let table: [(usize, &[(f64, f64)]); 5] = [
        (2, &[(0.5773502691896257, 1.0)]),
        (
            3,
            &[(0.0, 0.8888888888888888), (0.7745966692414834, 0.5555555555555556)],
        ),
        (
            4,
            &[
                (0.3399810435848563, 0.6521451548625461),
                (0.8611363115940526, 0.3478548451374538),
            ],
        ),
        (
            5,
            &[
                (0.0, 0.5688888888888889),
                (0.5384693101056831, 0.4786286704993665),
                (0.906179845938664, 0.2369268850561891),
            ],
        ),
        (
            16,
            &[
                (0.0950125098376374, 0.1894506104550685),
                (0.2816035507792589, 0.1826034150449236),
                (0.4580167776572274, 0.1691565193950025),
                (0.6178762444026438, 0.1495959888165767),
                (0.755404408355003, 0.1246289712555339),
                (0.8656312023878318, 0.0951585116824928),
                (0.9445750230732326, 0.0622535239386479),
                (0.9894009349916499, 0.0271524594117541),
            ],
        ),
    ];
    for (n, rows) in table {
        let rule = gauss_legendre(n);
        let half = n / 2;
        for (k, &(x, w)) in rows.iter().enumerate() {
            // Positive abscissae start at index n/2 (the middle one for odd n is 0).
            let i = half + k;
            // Tables print 16 digits: agreement to 1e-15.
            assert!((rule.points()[i] - x).abs() < 1e-15, "n={n} x{k}: {}", rule.points()[i]);
            assert!(
                (rule.weights()[i] - w).abs() < 1e-15,
                "n={n} w{k}: {}",
                rule.weights()[i]
            );
        }
    }
}

#[test]
fn gauss_rules_integrate_degree_2n_minus_1_exactly() {
    for n in 1..=MAX_GAUSS_POINTS {
        let rule = gauss_legendre(n);
        assert_eq!(rule.len(), n);
        assert!(rule.points().windows(2).all(|w| w[0] < w[1]));
        let integral = |d: i32| -> f64 {
            rule.points()
                .iter()
                .zip(rule.weights())
                .map(|(x, w)| w * x.powi(d))
                .sum()
        };
        for d in 0..=(2 * n as i32 - 1) {
            // ∫₋₁¹ x^d dx = 2/(d + 1) for even d, 0 for odd; round-off grows with n.
            let exact = if d % 2 == 0 { 2.0 / (d as f64 + 1.0) } else { 0.0 };
            assert!((integral(d) - exact).abs() < 1e-14, "n={n} degree {d}");
        }
        // Degree 2n is not exact, and misses by the Gauss remainder
        // 2^(2n+1)(n!)⁴/((2n+1)((2n)!)²) for x^(2n) (Abramowitz & Stegun 25.4.30).
        let d = 2 * n as i32;
        let factorial = |k: usize| (1..=k).map(|i| i as f64).product::<f64>();
        let remainder = 2f64.powi(d + 1) * factorial(n).powi(4) / ((d as f64 + 1.0) * factorial(2 * n).powi(2));
        let missed = 2.0 / (d as f64 + 1.0) - integral(d);
        assert!(
            (missed - remainder).abs() < 1e-14 + 1e-6 * remainder,
            "n={n}: {missed} vs {remainder}"
        );
    }
}

#[test]
fn tensor_rule_integrates_polynomials_on_a_sub_square() {
    // ∫₀^1∫₋₁^0.5 ξ⁵η³ dη dξ = (1/6)(0.5⁴ − 1)/4.
    let coords = flat([-1.0, 1.0], [-1.0, 1.0], 0.0);
    let mut sum = 0.0;
    integrate_rect(&coords, [0.0, 1.0], [-1.0, 0.5], 3, |p, da| {
        sum += p.parent[0].powi(5) * p.parent[1].powi(3) * da
    });
    assert!((sum - (1.0 / 6.0) * (0.0625 - 1.0) / 4.0).abs() < 1e-15);
}

/// ∫∫ over [0,a]×[0,b] of 1/r from the corner (0,0): in polar coordinates each of the two
/// triangles cut by the diagonal gives a·∫₀^θ₀ sec θ dθ = a·ln((b + √(a²+b²))/a), so
/// I = a·asinh(b/a) + b·asinh(a/b); the square a = b gives 2a·ln(1 + √2).
fn corner_potential(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        a * (b / a).asinh() + b * (a / b).asinh()
    }
}

/// The same from a point at height h above the corner: the antiderivative
/// F(x, y) = x·ln(y + R) + y·ln(x + R) − h·atan(xy/(hR)), R = √(x²+y²+h²), has ∂²F/∂x∂y = 1/R,
/// so I = F(a, b) − F(a, 0) − F(0, b) + F(0, 0).
fn corner_potential_above(a: f64, b: f64, h: f64) -> f64 {
    let f = |x: f64, y: f64| {
        let r = (x * x + y * y + h * h).sqrt();
        let log = |v: f64, w: f64| if v == 0.0 { 0.0 } else { v * (w + r).ln() };
        log(x, y) + log(y, x) - h * (x * y / (h * r)).atan()
    };
    f(a, b) - f(a, 0.0) - f(0.0, b) + f(0.0, 0.0)
}

/// Potential of [x0,x1]×[y0,y1] at (px, py) in its plane, by superposing four corner rectangles.
fn rectangle_potential(x: [f64; 2], y: [f64; 2], p: [f64; 2], h: f64) -> f64 {
    let mut sum = 0.0;
    for dx in [p[0] - x[0], x[1] - p[0]] {
        for dy in [p[1] - y[0], y[1] - p[1]] {
            sum += if h == 0.0 {
                corner_potential(dx, dy)
            } else {
                corner_potential_above(dx, dy, h)
            };
        }
    }
    sum
}

#[test]
fn one_over_r_from_corner_edge_and_interior_points() {
    let (x, y) = ([0.0, 2.0], [0.0, 2.0]);
    let coords = flat(x, y, 0.0);
    // 2a·ln(1 + √2) for the corner of the square of side a = 2.
    assert!((rectangle_potential(x, y, [0.0, 0.0], 0.0) - 4.0 * (1.0 + 2f64.sqrt()).ln()).abs() < 1e-14);
    let rule = AdaptiveRule::default();
    // Corner, mid-side and centre nodes, a generic edge point and a generic interior point.
    // Patches: two triangles from a corner, four from a mid-side, eight from the centre (split
    // at the feet of the perpendiculars); the edge point's near edge graded in two: five.
    let cases = [
        ([0.0, 0.0], 2),
        ([1.0, 0.0], 4),
        ([1.0, 1.0], 8),
        ([2.0, 0.6], 5),
        ([0.7, 1.3], 8),
        ([0.3, 0.2], 12),
    ];
    for (p, patches) in cases {
        let source = [p[0], p[1], 0.0];
        let mut sum = 0.0;
        let count = integrate_adaptive(&coords, source, &[], &rule, |q, da| {
            sum += da / norm(sub(q.position, source))
        });
        assert_eq!(
            (count.treatment, count.patches, count.points),
            (Treatment::Singular, patches, 100 * patches)
        );
        let exact = rectangle_potential(x, y, p, 0.0);
        // Duffy with 10 points: the remaining integrand 1/|Q(v) − P| is analytic; 1e-9 relative.
        assert!(((sum - exact) / exact).abs() < 1e-9, "{p:?}: {sum} vs {exact}");
    }
    // 6 × 6 Duffy points on the two triangles of a corner source: pinned.
    let mut sum = 0.0;
    integrate_duffy(&coords, [-1.0, -1.0], 6, |q, da| sum += da / norm(q.position));
    assert!(((sum - rectangle_potential(x, y, [0.0, 0.0], 0.0)) / sum).abs() < 1e-7);
}

#[test]
fn near_singular_one_over_r_above_and_beside_the_element() {
    let (x, y) = ([0.0, 2.0], [0.0, 2.0]);
    let coords = flat(x, y, 0.0);
    let rule = AdaptiveRule::default();
    let mut previous_points = 0;
    // Sources ever closer above the interior point (0.7, 1.3), and one beside the element.
    for h in [2.0, 1.0, 0.1, 0.01, 0.001, 1e-5] {
        let source = [0.7, 1.3, h];
        let mut sum = 0.0;
        let count = integrate_adaptive(&coords, source, &[], &rule, |q, da| {
            sum += da / norm(sub(q.position, source))
        });
        assert_eq!(
            count.treatment,
            if h < NEAR_SINGULAR_HEIGHT * element_size(&coords) {
                Treatment::NearSingular
            } else {
                Treatment::Regular
            }
        );
        let exact = rectangle_potential(x, y, [0.7, 1.3], h);
        // The Lachat-Watson tolerance 1e-8 per patch; 1e-7 relative overall.
        assert!(((sum - exact) / exact).abs() < 1e-7, "h={h}: {sum} vs {exact}");
        // Nearer sources need more points.
        assert!(count.points >= previous_points);
        previous_points = count.points;
    }
    let source = [2.5, 1.0, 0.0];
    let mut sum = 0.0;
    integrate_adaptive(&coords, source, &[], &rule, |q, da| {
        sum += da / norm(sub(q.position, source))
    });
    let exact = corner_potential(2.5, 1.0) + corner_potential(2.5, 1.0) - 2.0 * corner_potential(0.5, 1.0);
    assert!(((sum - exact) / exact).abs() < 1e-7, "{sum} vs {exact}");
}

#[test]
fn lachat_watson_counts() {
    // L/R = 1, m = 1: 2·4^(−2n) ≤ 1e-8 first at n = 7 (2·4^-14 = 7.5e-9).
    assert_eq!(lachat_watson_points(1.0, 1.0, 1, 1e-8, 1), Some(7));
    // Far sources take the minimum; a source on the region is refused.
    assert_eq!(lachat_watson_points(1.0, 100.0, 1, 1e-8, 4), Some(4));
    assert_eq!(lachat_watson_points(1.0, 0.0, 1, 1e-8, 4), None);
    assert_eq!(lachat_watson_points(4.0, 1.0, 1, 1e-8, 4), None);
    // Stronger singularities need more points.
    assert!(lachat_watson_points(1.0, 1.0, 3, 1e-8, 1).unwrap() > 7);
}

/// Area of the disc of radius r about c inside the element, against πr² (disc inside, the
/// source on the element) and the circular segment r²·acos(d/r) − d·√(r² − d²) (disc cut by
/// the edge x = 0 at distance d from its centre, the source off the element).
#[test]
fn disc_indicator_converges_with_subdivision() {
    let coords = flat([0.0, 2.0], [0.0, 2.0], 0.0);
    let segment = |r: f64, d: f64| r * r * (d / r).acos() - d * (r * r - d * d).sqrt();
    // Seven placements per family: one placement's error oscillates with how the circle meets
    // the quadtree; the mean over placements shows the order.
    let inside: Vec<_> = (0..7)
        .map(|k| ([0.7 + 0.05 * k as f64, 0.9 + 0.03 * k as f64], 0.6, Treatment::Singular))
        .collect();
    let cut: Vec<_> = (0..7)
        .map(|k| ([-0.3 + 0.04 * k as f64, 1.0 + 0.01 * k as f64], 0.9, Treatment::Regular))
        .collect();
    for family in [inside, cut] {
        let mut mean_errors = Vec::new();
        for depth in 3..=8 {
            let rule = AdaptiveRule {
                max_depth: depth,
                ..AdaptiveRule::default()
            };
            let mut sum = 0.0;
            for &(c, r, treatment) in &family {
                let exact = if c[0] < 0.0 {
                    segment(r, -c[0])
                } else {
                    std::f64::consts::PI * r * r
                };
                let source = [c[0], c[1], 0.0];
                let mut area = 0.0;
                let count = integrate_adaptive(&coords, source, &[r], &rule, |q, da| {
                    if norm(sub(q.position, source)) < r {
                        area += da
                    }
                });
                assert_eq!((count.depth, count.treatment), (depth, treatment));
                sum += (area - exact).abs() / exact;
            }
            mean_errors.push(sum / family.len() as f64);
        }
        // At least first order: the crossed patches' area halves with each level (observed
        // 1.4 to 1.5, the Gauss rule on a crossed patch partly cancels). Fit the slope of
        // log₂ error against level; demand 1.
        let n = mean_errors.len() as f64;
        let logs: Vec<f64> = mean_errors.iter().map(|e| e.log2()).collect();
        let (mx, my) = ((n - 1.0) / 2.0, logs.iter().sum::<f64>() / n);
        let (num, den) = logs.iter().enumerate().fold((0.0, 0.0), |(a, b), (k, l)| {
            let dx = k as f64 - mx;
            (a + dx * (l - my), b + dx * dx)
        });
        let order = -num / den;
        assert!(order > 1.0, "observed order {order}, mean errors {mean_errors:?}");
        assert!(*mean_errors.last().unwrap() < 5e-5, "mean errors {mean_errors:?}");
    }
}

/// The paper's case: two abutment footings 12 m apart (clear gap between them), footing lines
/// from the FE abutment mesh (as `bridge::model::add_abutment` builds them).
fn paper_mesh() -> (SurfaceMesh, Vec<Footprint>, Vec<FootprintLines>) {
    let (lf, tw, width, h) = (2.0, 0.5, 6.0, 0.5);
    let mut footprints = Vec::new();
    let mut lines = Vec::new();
    for xb in [0.0, 12.0] {
        footprints.push(([xb - lf, xb + lf], [-width / 2.0, width / 2.0]));
        let x = grid(vec![xb - lf, xb - tw, xb, xb + tw, xb + lf], h);
        let y = grid(vec![-width / 2.0, width / 2.0, -1.0, 1.0], h);
        lines.push((x, y));
    }
    (surface_mesh(-3.0, &footprints, &lines, 4.0, 1.5), footprints, lines)
}

#[test]
fn mesh_area_is_the_bounding_box() {
    let (mesh, _, _) = paper_mesh();
    let area: f64 = (0..mesh.elements.len())
        .map(|e| element_area(&mesh.element_coords(e)))
        .sum();
    // Bounding box [−2 − 4, 14 + 4] × [−3 − 4, 3 + 4] = 24 × 14.
    assert!((area - 24.0 * 14.0).abs() < 1e-11, "{area}");
    assert_eq!(mesh.x_lines.first(), Some(&-6.0));
    assert_eq!(mesh.x_lines.last(), Some(&18.0));
    assert_eq!(mesh.nodes.len(), mesh.x_lines.len() * mesh.y_lines.len());
    assert_eq!(mesh.elements.len(), (mesh.x_lines.len() / 2) * (mesh.y_lines.len() / 2));
    // Merged nodes: no two nodes coincide, every node is used.
    let mut used = vec![false; mesh.nodes.len()];
    mesh.elements.iter().flatten().for_each(|&a| used[a] = true);
    assert!(used.iter().all(|u| *u));
    let mut sorted = mesh.nodes.clone();
    sorted.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    assert!(
        sorted
            .windows(2)
            .all(|w| (w[0][0] - w[1][0]).abs() + (w[0][1] - w[1][1]).abs() > 1e-9)
    );
    // Free-surface elements are at most the element size; all Jacobians positive, normals +z.
    for e in 0..mesh.elements.len() {
        let c = mesh.element_coords(e);
        let (dx, dy) = (c[1][0] - c[0][0], c[3][1] - c[0][1]);
        assert!(dx <= 1.5 + 1e-9 && dy <= 1.5 + 1e-9);
        for &[xi, eta] in &NODE_PARENT {
            let p = surface_point(&c, xi, eta);
            assert!(p.jacobian > 0.0 && p.normal == [0.0, 0.0, 1.0]);
            assert_eq!(p.position[2], -3.0);
        }
    }
}

#[test]
fn footprint_elements_cover_the_footprints_exactly() {
    let (mesh, footprints, _) = paper_mesh();
    for (k, (x, y)) in footprints.iter().enumerate() {
        let area: f64 = (0..mesh.elements.len())
            .filter(|&e| mesh.footprint[e] == Some(k))
            .map(|e| element_area(&mesh.element_coords(e)))
            .sum();
        assert!(
            (area - (x[1] - x[0]) * (y[1] - y[0])).abs() < 1e-12,
            "footprint {k}: {area}"
        );
    }
    // The 8 m gap between the footings (x from 2 to 10) is free surface.
    for (e, tag) in mesh.footprint.iter().enumerate() {
        let c = mesh.element_coords(e);
        let centre = c[8];
        let inside = footprints
            .iter()
            .position(|(x, y)| centre[0] > x[0] && centre[0] < x[1] && centre[1] > y[0] && centre[1] < y[1]);
        assert_eq!(*tag, inside);
    }
    assert!(mesh.element_coords(0)[8][0] < -2.0 && mesh.footprint[0].is_none());
    assert!(mesh.footprint.iter().any(|t| t.is_none()));
}

#[test]
fn footing_base_nodes_are_mesh_nodes() {
    let (mesh, _, lines) = paper_mesh();
    for (k, (x, y)) in lines.iter().enumerate() {
        let nodes = mesh.footprint_nodes(k);
        // The footprint's nodes are exactly the FE base grid (its lines already pair evenly).
        assert_eq!(nodes.len(), x.len() * y.len(), "footprint {k}");
        for &xi in x {
            for &yj in y {
                let n = mesh
                    .node_at(xi, yj)
                    .unwrap_or_else(|| panic!("no node at ({xi}, {yj})"));
                assert_eq!(mesh.nodes[n], [xi, yj, -3.0]);
                assert!(nodes.contains(&n));
            }
        }
    }
}

/// A footing grid with an odd number of intervals (lines 0, 0.3, 0.6, 1) gets one extra
/// line, placed where the elements stay most even, and keeps every given line.
#[test]
fn odd_footing_grids_keep_their_lines() {
    let footprint = ([0.0, 1.0], [0.0, 1.0]);
    let given = (vec![0.0, 0.3, 0.6, 1.0], vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    let mesh = surface_mesh(0.0, &[footprint], std::slice::from_ref(&given), 1.0, 1.0);
    for &x in &given.0 {
        assert!(crate::fem::grid::position(&mesh.x_lines, x).is_some(), "x line {x}");
    }
    for &y in &given.1 {
        assert!(crate::fem::grid::position(&mesh.y_lines, y).is_some(), "y line {y}");
    }
    let inside: Vec<f64> = mesh
        .x_lines
        .iter()
        .copied()
        .filter(|x| (0.0..=1.0).contains(x))
        .collect();
    // Splitting 0.6–1 (0.4 wide) gives elements (0, 0.3, 0.6) and (0.6, 0.8, 1): both even.
    assert_eq!(inside, vec![0.0, 0.3, 0.6, 0.8, 1.0]);
    let area: f64 = (0..mesh.elements.len())
        .map(|e| element_area(&mesh.element_coords(e)))
        .sum();
    assert!((area - 9.0).abs() < 1e-12);
}
