//! Blocks of consecutive output samples stored as columns, one array per quantity.
//!
//! A sweep case does the same arithmetic at every sample (q̈, the tyre loads, the energy
//! meter's link ends). Done sample by sample inside the recurrence, its 6- and 12-element
//! vectors fill SIMD lanes badly and need shuffles; done on a block of samples in columns, each
//! lane is one sample, every loop is a straight vertical loop, and the compiler vectorises it
//! without shuffles. Each lane runs exactly the per-sample formula (no reordering, no FMA), so
//! the figures are the per-sample ones bit for bit.

use crate::excitation::SampledInput;
use crate::model::{AccelerationMap, NQ, NU, NX, TyreLoadMap};

/// Samples per block: 64 keeps a block's columns (about 16 KiB) in the L1 cache.
pub(crate) const BLOCK: usize = 64;

/// One quantity over the samples of a block.
pub(crate) type Column = [f64; BLOCK];

/// The per-sample quantities of up to [`BLOCK`] consecutive samples, in columns; lanes at and
/// beyond `n` are stale and never read.
#[derive(Debug, Clone)]
pub(crate) struct SampleBlock {
    /// Samples held.
    pub n: usize,
    /// Index of the first sample in the run.
    pub k0: usize,
    /// State x_j (coordinates in m or rad, then their rates).
    pub x: [Column; NX],
    /// Road elevation ζ under each axle, m.
    pub u: [Column; NU],
    /// Road rate ζ̇ on the interval after each sample, m/s.
    pub rate: [Column; NU],
    /// Road rate ζ̇ on the interval before each sample, m/s.
    pub rate_before: [Column; NU],
    /// q̈ with the rate after each sample (right-continuous), m/s² or rad/s².
    pub acc_right: [Column; NQ],
    /// q̈ with the rate before each sample (left limit), m/s² or rad/s².
    pub acc_left: [Column; NQ],
    /// Tyre loads [front, rear], N.
    pub load: [Column; 2],
    /// The road rate after the last sample of the previous block (the rate before lane 0),
    /// m/s.
    carried_rate: [f64; NU],
}

impl Default for SampleBlock {
    fn default() -> Self {
        let z = [0.0; BLOCK];
        Self {
            n: 0,
            k0: 0,
            x: [z; NX],
            u: [z; NU],
            rate: [z; NU],
            rate_before: [z; NU],
            acc_right: [z; NQ],
            acc_left: [z; NQ],
            load: [z; 2],
            carried_rate: [0.0; NU],
        }
    }
}

impl SampleBlock {
    /// An empty block at the start of a run.
    pub(crate) fn reset(&mut self) {
        self.n = 0;
        self.k0 = 0;
        self.carried_rate = [0.0; NU];
    }

    /// Append the state `x` of the next sample; true when the block is full.
    #[inline(always)]
    pub(crate) fn push_state(&mut self, x: &[f64; NX]) -> bool {
        let t = self.n;
        for (col, &v) in self.x.iter_mut().zip(x) {
            col[t] = v;
        }
        self.n = t + 1;
        self.n == BLOCK
    }

    /// Empty the block for the samples that follow its `n`, carrying its last road rate.
    pub(crate) fn advance(&mut self) {
        if let Some(last) = self.n.min(BLOCK).checked_sub(1) {
            self.carried_rate = [self.rate[0][last], self.rate[1][last]];
        }
        self.k0 += self.n;
        self.n = 0;
    }

    /// The state of lane `t`.
    #[inline(always)]
    pub(crate) fn state(&self, t: usize) -> [f64; NX] {
        std::array::from_fn(|j| self.x[j][t])
    }

    /// State, road and rate after the sample in lane `t`.
    #[inline(always)]
    pub(crate) fn point(&self, t: usize) -> ([f64; NX], [f64; NU], [f64; NU]) {
        (
            self.state(t),
            Self::lane(&self.u, t),
            Self::lane(&self.rate, t),
        )
    }

    /// The value of `cols` in lane `t`.
    #[inline(always)]
    pub(crate) fn lane<const C: usize>(cols: &[Column; C], t: usize) -> [f64; C] {
        std::array::from_fn(|j| cols[j][t])
    }

    /// Fill the road, the rates, q̈ at both limits and the tyre loads of the block's `n` states
    /// from `input`, with the arithmetic of [`SampledInput::rate`], [`AccelerationMap`] and
    /// [`TyreLoadMap`]. Lane 0's rate before the sample is the one [`Self::advance`] carried
    /// over (unused for a run's first sample, which has no interval before it).
    #[inline(always)]
    pub(crate) fn derive(
        &mut self,
        input: &SampledInput,
        map: &AccelerationMap,
        tyres: &TyreLoadMap,
    ) {
        let n = self.n.min(BLOCK);
        if n == 0 {
            return;
        }
        let samples = &input.samples[self.k0..self.k0 + n];
        for (t, z) in samples.iter().enumerate() {
            for m in 0..NU {
                self.u[m][t] = z[m];
            }
        }
        // ζ̇_k = (ζ_{k+1} − ζ_k)/h, SampledInput::rate's formula on the road column; the last
        // lane's interval may lie beyond the block, or be the run's last one.
        let h = input.step_s;
        let tail = input.rate(self.k0 + n - 1);
        for m in 0..NU {
            for t in 0..n - 1 {
                self.rate[m][t] = (self.u[m][t + 1] - self.u[m][t]) / h;
            }
            self.rate[m][n - 1] = tail[m];
            self.rate_before[m][0] = self.carried_rate[m];
            for t in 1..n {
                self.rate_before[m][t] = self.rate[m][t - 1];
            }
        }
        for t in 0..n {
            let (x, u, r) = self.point(t);
            let a = map.accelerations(&x, &u, &r);
            for (col, a) in self.acc_right.iter_mut().zip(a) {
                col[t] = a;
            }
        }
        for t in 0..n {
            let (r, before) = (Self::lane(&self.rate, t), Self::lane(&self.rate_before, t));
            // The interval before the sample had the previous rate (tyre damping makes q̈ jump).
            let jump = map.rate_accelerations(&[before[0] - r[0], before[1] - r[1]]);
            for ((left, right), j) in self.acc_left.iter_mut().zip(&self.acc_right).zip(jump) {
                left[t] = right[t] + j;
            }
        }
        for t in 0..n {
            let (x, u, r) = self.point(t);
            let z = tyres.loads(&x, &u, &r);
            self.load[0][t] = z[0];
            self.load[1][t] = z[1];
        }
    }
}
