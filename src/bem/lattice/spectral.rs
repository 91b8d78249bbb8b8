//! The lattice's history sum as 2D convolutions done by FFT (issue 20, item 1).
//!
//! On the lattice the history of lag q at a node of class c and cell i is a correlation over
//! the elements e: h_c[i] = Σ_e Σ_k B^q_{c,k}[e − i] w_k[e], B the entry of the offset e − i
//! and w_k[e] the field at the element's node k (the traction masked to the loaded elements for
//! G, the displacement for H). On a periodic grid of Lx ≥ 2Ex by Ly ≥ 2Ey cells, with B placed
//! at its offset modulo the grid and the fields zero beyond the mesh, no wrapped term meets a
//! real one, and ĥ_c = Σ_k conj(B̂_{c,k}) ŵ_k (real B). A step then costs the transforms of its
//! 54 fields (9 nodes × 3 components, for G and for H), a product per lag, kernel entry and
//! frequency, and 12 inverse transforms (4 classes × 3 components), instead of a pass over every
//! (node, element) pair per lag.
//!
//! [`SpectralKernels`] holds conj(B̂) of every lag, shared read-only like the lags themselves;
//! [`SpectralHistory`] holds the transforms of the past fields of one marching (its own state:
//! a soil put at rest under a load refills it). Checked against the direct lattice sum to
//! round-off (`tests::spectral_history_is_the_direct_history`).

#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::{Lattice, LatticeLags};

/// 2D real transforms on an Lx × Ly grid, the real data [x][y] (y contiguous), the spectra
/// [ky][x] with ky ≤ Ly/2 (the rest follows from the data being real).
struct Fft2 {
    lx: usize,
    ly: usize,
    ky: usize,
    r2c: Arc<dyn RealToComplex<f64>>,
    c2r: Arc<dyn ComplexToReal<f64>>,
    forward_x: Arc<dyn Fft<f64>>,
    inverse_x: Arc<dyn Fft<f64>>,
}

/// Scratch of one thread's transforms.
struct Scratch {
    row: Vec<Complex64>,
    real_row: Vec<f64>,
    y: Vec<Complex64>,
    x: Vec<Complex64>,
}

impl Fft2 {
    fn new(lx: usize, ly: usize) -> Self {
        let mut real = RealFftPlanner::<f64>::new();
        let mut complex = FftPlanner::<f64>::new();
        Fft2 {
            lx,
            ly,
            ky: ly / 2 + 1,
            r2c: real.plan_fft_forward(ly),
            c2r: real.plan_fft_inverse(ly),
            forward_x: complex.plan_fft_forward(lx),
            inverse_x: complex.plan_fft_inverse(lx),
        }
    }

    fn frequencies(&self) -> usize {
        self.ky * self.lx
    }

    fn scratch(&self) -> Scratch {
        let y = self.r2c.get_scratch_len().max(self.c2r.get_scratch_len());
        let x = self
            .forward_x
            .get_inplace_scratch_len()
            .max(self.inverse_x.get_inplace_scratch_len());
        Scratch {
            row: vec![Complex64::new(0.0, 0.0); self.ky],
            real_row: vec![0.0; self.ly],
            y: vec![Complex64::new(0.0, 0.0); y],
            x: vec![Complex64::new(0.0, 0.0); x],
        }
    }

    /// The spectrum of `real` (Lx·Ly, overwritten) into `out` (Ky·Lx).
    fn forward(&self, real: &mut [f64], out: &mut [Complex64], s: &mut Scratch) {
        for x in 0..self.lx {
            let row = &mut real[x * self.ly..(x + 1) * self.ly];
            // Lengths are the plan's, so the transform cannot fail.
            let _ = self.r2c.process_with_scratch(row, &mut s.row, &mut s.y);
            for (k, v) in s.row.iter().enumerate() {
                out[k * self.lx + x] = *v;
            }
        }
        for column in out.chunks_exact_mut(self.lx) {
            self.forward_x.process_with_scratch(column, &mut s.x);
        }
    }

    /// The real data (times Lx·Ly) of the spectrum `spectrum` (overwritten) into `real`.
    fn inverse(&self, spectrum: &mut [Complex64], real: &mut [f64], s: &mut Scratch) {
        for column in spectrum.chunks_exact_mut(self.lx) {
            self.inverse_x.process_with_scratch(column, &mut s.x);
        }
        for x in 0..self.lx {
            for k in 0..self.ky {
                s.row[k] = spectrum[k * self.lx + x];
            }
            // The data are real: the first (and, for even Ly, the last) term is real.
            s.row[0].im = 0.0;
            if self.ly.is_multiple_of(2) {
                s.row[self.ky - 1].im = 0.0;
            }
            let _ = self.c2r.process_with_scratch(&mut s.row, &mut s.real_row, &mut s.y);
            real[x * self.ly..(x + 1) * self.ly].copy_from_slice(&s.real_row);
        }
    }
}

/// The conjugate spectra of every lag's entries on the periodic grid (module docs), shared by
/// the marchings on one soil.
pub struct SpectralKernels {
    lattice: Lattice,
    fft: Fft2,
    lags: usize,
    /// The (G or H, component 3·k_out + i) pairs some entry of some lag has non-zero, in order:
    /// on the flat surface G_xz, G_zx, G_yz, G_zy and H_xx, H_yy, H_zz, H_xy, H_yx vanish
    /// (r ⊥ n), so about half the products are never made.
    active: Vec<(usize, usize)>,
    /// conj(B̂) of G and −conj(B̂) of H, [q][active pair][class][node k][frequency].
    kernels: Vec<Complex64>,
    /// Per element, its nine nodes and whether it carries traction.
    elements: Vec<[usize; 9]>,
    loaded: Vec<bool>,
}

/// Fields a step transforms: G and H × 9 element nodes × 3 components.
const FIELDS: usize = 54;

/// Smallest length ≥ n whose prime factors are 2, 3 and 5 (fast transforms).
pub(super) fn smooth_length(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut r = m;
            for p in [2, 3, 5] {
                while r % p == 0 {
                    r /= p;
                }
            }
            r == 1
        })
        .unwrap_or(n)
}

impl SpectralKernels {
    /// The spectra of every lag of `lags` (in parallel, a lag and class at a time).
    pub fn new(lags: &LatticeLags) -> Self {
        use rayon::prelude::*;
        let lattice = lags.lattice;
        let fft = Fft2::new(smooth_length(2 * lattice.ex), smooth_length(2 * lattice.ey));
        let (lx, ly, nf) = (fft.lx, fft.ly, fft.frequencies());
        let count = lags.lag_count();
        let active: Vec<(usize, usize)> = (0..2)
            .flat_map(|which| (0..9).map(move |comp| (which, comp)))
            .filter(|&(which, comp)| {
                lags.lags.iter().any(|m| {
                    let blocks = if which == 0 { &m.g } else { &m.h };
                    blocks.iter().flatten().any(|b| b[comp] != 0.0)
                })
            })
            .collect();
        let block = 36 * nf;
        let mut kernels = vec![Complex64::new(0.0, 0.0); count * active.len() * block];
        kernels.par_chunks_mut(block).enumerate().for_each(|(index, out)| {
            let (q, (which, comp)) = (index / active.len(), active[index % active.len()]);
            let m = &lags.lags[q];
            let mut s = fft.scratch();
            let mut real = vec![0.0; lx * ly];
            for c in 0..4 {
                for k in 0..9 {
                    real.fill(0.0);
                    for j in m.class_start[c]..m.class_start[c + 1] {
                        let [mx, my] = m.offsets[j];
                        let x = mx.rem_euclid(lx as i32) as usize;
                        let y = my.rem_euclid(ly as i32) as usize;
                        real[x * ly + y] = if which == 0 { m.g[j][k][comp] } else { m.h[j][k][comp] };
                    }
                    let at = (c * 9 + k) * nf;
                    let spectrum = &mut out[at..at + nf];
                    fft.forward(&mut real, spectrum, &mut s);
                    // conj(B̂) for G, −conj(B̂) for H: the history subtracts H's terms.
                    let sign = if which == 0 { 1.0 } else { -1.0 };
                    for v in spectrum.iter_mut() {
                        *v = v.conj() * sign;
                    }
                }
            }
        });
        SpectralKernels {
            lattice,
            fft,
            lags: count,
            active,
            kernels,
            elements: lags.elements.clone(),
            loaded: lags.loaded.clone(),
        }
    }

    /// Numbers stored (a complex one counts two).
    pub fn stored_entries(&self) -> usize {
        2 * self.kernels.len()
    }

    /// A history state for one marching on these kernels, empty, for `columns` histories
    /// marched together (their rings and sums laid out as
    /// [`history_columns_into`](super::super::marching::history_columns_into) lays them:
    /// `[(slot · dofs + d) · columns + c]`). It holds the transforms of `lag_count()` steps of
    /// every column: 54 × columns spectra a step.
    pub fn history(&self, columns: usize) -> SpectralHistory {
        SpectralHistory {
            spectra: vec![Complex64::new(0.0, 0.0); self.lags * columns * FIELDS * self.fft.frequencies()],
            step_of_slot: vec![None; self.lags],
            block: None,
            columns,
        }
    }

    /// The numbers a [`SpectralHistory`] of `columns` holds (a complex one counts two).
    pub fn history_entries(&self, columns: usize) -> usize {
        2 * self.lags * columns * FIELDS * self.fft.frequencies()
    }

    /// The spectra of one step's fields (`u`, `p`: 3 per node, `columns` values each) into
    /// `out` ([column][54 fields][frequency]).
    fn transform_fields(&self, u: &[f64], p: &[f64], columns: usize, out: &mut [Complex64]) {
        use rayon::prelude::*;
        let (ex, ey, ly) = (self.lattice.ex, self.lattice.ey, self.fft.ly);
        let nf = self.fft.frequencies();
        let r = columns;
        out.par_chunks_mut(nf).enumerate().for_each(|(index, spectrum)| {
            let (col, field) = (index / FIELDS, index % FIELDS);
            let (which, k, i) = (field / 27, (field / 3) % 9, field % 3);
            let mut s = self.fft.scratch();
            let mut real = vec![0.0; self.fft.lx * ly];
            for ey_ in 0..ey {
                for ex_ in 0..ex {
                    let e = ey_ * ex + ex_;
                    let b = self.elements[e][k];
                    let at = (3 * b + i) * r + col;
                    real[ex_ * ly + ey_] = if which == 0 {
                        if self.loaded[e] { p[at] } else { 0.0 }
                    } else {
                        u[at]
                    };
                }
            }
            self.fft.forward(&mut real, spectrum, &mut s);
        });
    }

    /// Σ_q d_q (G^q p^{n−q} − H^q u^{n−q}) over first_lag ≤ q ≤ n − 1 into `rhs` (3 per node),
    /// as [`LatticeLags::history_into`] sums it, from the rings `history` (u, p; slot m % ring
    /// for step m) through the transforms kept in `state`.
    ///
    /// The lags q ≥ [`BLOCK`] of the steps n … n + BLOCK − 1 read only steps before n, so they
    /// are summed together when step n is asked for first (`state` keeps them): each kernel is
    /// read once per BLOCK steps instead of every step, and each step adds its lags below BLOCK.
    /// Steps asked for in order, with the rings only growing, reuse that sum; any other step
    /// starts a new block.
    pub fn history_into(
        &self,
        state: &mut SpectralHistory,
        damping: &[f64],
        history: [&[f64]; 2],
        n: usize,
        first_lag: usize,
        rhs: &mut [f64],
    ) {
        let ring = self.lags;
        let r = state.columns;
        let width = rhs.len();
        let nf = self.fft.frequencies();
        let per_slot = r * FIELDS * nf;
        let last = ring.min(n);
        // The transforms of the steps this sum and a new block would read.
        for m in n.saturating_sub(ring - 1).max(1)..=n.saturating_sub(first_lag) {
            let slot = m % ring;
            if state.step_of_slot[slot] != Some(m) {
                let u = &history[0][slot * width..(slot + 1) * width];
                let p = &history[1][slot * width..(slot + 1) * width];
                let out = &mut state.spectra[slot * per_slot..(slot + 1) * per_slot];
                self.transform_fields(u, p, r, out);
                state.step_of_slot[slot] = Some(m);
            }
        }
        let fresh = match &state.block {
            Some(b) => !(b.first_lag == first_lag && b.start <= n && n < b.start + BLOCK),
            None => true,
        };
        if fresh {
            let targets: Vec<(usize, std::ops::Range<usize>)> = (0..BLOCK)
                .map(|b| (n + b, BLOCK.max(first_lag)..ring.min(n + b)))
                .collect();
            let far = self.accumulate(&state.spectra, r, damping, &targets);
            state.block = Some(Block {
                start: n,
                first_lag,
                far,
            });
        }
        let Some(block) = &state.block else { return };
        let near = self.accumulate(
            &state.spectra,
            r,
            damping,
            &[(n, first_lag..last.min(BLOCK.max(first_lag)))],
        );
        let mut total = near.into_iter().next().unwrap_or_default();
        for (t, f) in total.iter_mut().zip(&block.far[n - block.start]) {
            *t += f;
        }
        self.outputs_into(total, r, rhs);
    }

    /// Per target (step n, its lags), the 12 outputs' spectra of each of the `columns` (column,
    /// class c, component k_out: [(column · 4 + c) · 3 + k_out][frequency]) of
    /// Σ_q d_q (Ĝ^q p̂^{n−q} − Ĥ^q û^{n−q}) over the target's lags, the frequencies in bands (one
    /// task each), each kernel read once for every target and column.
    fn accumulate(
        &self,
        spectra: &[Complex64],
        columns: usize,
        damping: &[f64],
        targets: &[(usize, std::ops::Range<usize>)],
    ) -> Vec<Vec<Complex64>> {
        use rayon::prelude::*;
        let ring = self.lags;
        let nf = self.fft.frequencies();
        let zero = Complex64::new(0.0, 0.0);
        let lo_lag = targets.iter().map(|t| t.1.start).min().unwrap_or(0);
        let hi_lag = targets.iter().map(|t| t.1.end).max().unwrap_or(0);
        let bands = rayon::current_num_threads().max(1) * 2;
        let width = nf.div_ceil(bands);
        let partial: Vec<(usize, usize, Vec<Complex64>)> = (0..bands)
            .filter_map(|band| {
                let lo = band * width;
                let hi = (lo + width).min(nf);
                (lo < hi).then_some((lo, hi))
            })
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|(lo, hi)| {
                let w = hi - lo;
                let t = targets.len() * columns;
                let out_block = 12 * w;
                let mut acc = vec![zero; t * out_block];
                let mut lag = vec![zero; t * out_block];
                for q in lo_lag..hi_lag {
                    let using: Vec<usize> = (0..targets.len()).filter(|&b| targets[b].1.contains(&q)).collect();
                    if using.is_empty() {
                        continue;
                    }
                    for &b in &using {
                        lag[b * columns * out_block..(b + 1) * columns * out_block].fill(zero);
                    }
                    for (pair, &(which, comp)) in self.active.iter().enumerate() {
                        if which == 1 && q == 0 {
                            continue;
                        }
                        let (ko, i) = (comp / 3, comp % 3);
                        for k in 0..9 {
                            for c in 0..4 {
                                let at = (((q * self.active.len() + pair) * 4 + c) * 9 + k) * nf;
                                let kernel = &self.kernels[at + lo..at + hi];
                                for &b in &using {
                                    let slot = (targets[b].0 - q) % ring;
                                    for col in 0..columns {
                                        let field = ((slot * columns + col) * FIELDS + which * 27 + k * 3 + i) * nf;
                                        let f = &spectra[field + lo..field + hi];
                                        let at = ((b * columns + col) * 12 + c * 3 + ko) * w;
                                        for ((o, a), x) in lag[at..at + w].iter_mut().zip(kernel).zip(f) {
                                            *o += a * x;
                                        }
                                    }
                                }
                            }
                        }
                    }
                    for &b in &using {
                        let range = b * columns * out_block..(b + 1) * columns * out_block;
                        for (a, l) in acc[range.clone()].iter_mut().zip(&lag[range]) {
                            *a += l * damping[q];
                        }
                    }
                }
                (lo, w, acc)
            })
            .collect();
        (0..targets.len())
            .map(|b| {
                let mut out = vec![zero; columns * 12 * nf];
                for (lo, w, acc) in &partial {
                    for o in 0..columns * 12 {
                        let from = (b * columns * 12 + o) * w;
                        out[o * nf + lo..o * nf + lo + w].copy_from_slice(&acc[from..from + w]);
                    }
                }
                out
            })
            .collect()
    }

    /// The outputs' spectra (`accumulate`'s layout, `columns` of 12) back on the grid, read at
    /// each class's nodes into `rhs` (3 per node, `columns` values each).
    fn outputs_into(&self, mut spectra: Vec<Complex64>, columns: usize, rhs: &mut [f64]) {
        use rayon::prelude::*;
        let nf = self.fft.frequencies();
        let node_columns = 2 * self.lattice.ex + 1;
        let scale = 1.0 / (self.fft.lx * self.fft.ly) as f64;
        let grids: Vec<Vec<f64>> = spectra
            .par_chunks_mut(nf)
            .map(|spectrum| {
                let mut real = vec![0.0; self.fft.lx * self.fft.ly];
                let mut s = self.fft.scratch();
                self.fft.inverse(spectrum, &mut real, &mut s);
                real
            })
            .collect();
        for (a, out) in rhs.chunks_exact_mut(3 * columns).enumerate() {
            let (ix, iy) = (a % node_columns, a / node_columns);
            let c = (ix % 2) + 2 * (iy % 2);
            let (x, y) = (ix / 2, iy / 2);
            for ko in 0..3 {
                for col in 0..columns {
                    out[ko * columns + col] = scale * grids[(col * 4 + c) * 3 + ko][x * self.fft.ly + y];
                }
            }
        }
    }
}

/// Steps whose far lags (q ≥ BLOCK) are summed together ([`SpectralKernels::history_into`]).
pub const BLOCK: usize = 8;

/// The far lags' sums of the steps start … start + BLOCK − 1.
#[derive(Clone)]
struct Block {
    start: usize,
    first_lag: usize,
    far: Vec<Vec<Complex64>>,
}

/// The transforms of one marching's past fields on [`SpectralKernels`]: the slot of step m
/// holds step m's once it has been read.
#[derive(Clone)]
pub struct SpectralHistory {
    spectra: Vec<Complex64>,
    step_of_slot: Vec<Option<usize>>,
    block: Option<Block>,
    columns: usize,
}

impl SpectralHistory {
    /// Forgets every transform (the rings were rewritten: a soil put at rest under a load).
    pub fn clear(&mut self) {
        self.step_of_slot.fill(None);
        self.block = None;
    }
}
