//! Loop statistics in fixed memory: a 1 µs-bin histogram up to 20 ms plus an overflow count,
//! so recording a sample is an array increment (no allocation, O(1)).

const BINS: usize = 20_000;

/// Histogram of durations in µs.
pub struct Histogram {
    bins: Box<[u32; BINS]>,
    overflow: u64,
    count: u64,
    max_ns: i64,
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram {
            bins: Box::new([0; BINS]),
            overflow: 0,
            count: 0,
            max_ns: 0,
        }
    }
}

/// Percentiles of a histogram, µs (bin upper edges; `max` exact).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Percentiles {
    pub count: u64,
    pub p50_us: f64,
    pub p99_us: f64,
    pub p999_us: f64,
    pub max_us: f64,
}

impl Histogram {
    #[inline]
    pub fn record_ns(&mut self, ns: i64) {
        let ns = ns.max(0);
        let bin = (ns / 1000) as usize;
        match self.bins.get_mut(bin) {
            Some(b) => *b = b.saturating_add(1),
            None => self.overflow += 1,
        }
        self.count += 1;
        self.max_ns = self.max_ns.max(ns);
    }

    fn quantile_us(&self, q: f64) -> f64 {
        let target = ((self.count as f64) * q).ceil().max(1.0) as u64;
        let mut seen = 0u64;
        for (i, b) in self.bins.iter().enumerate() {
            seen += *b as u64;
            if seen >= target {
                return (i + 1) as f64;
            }
        }
        self.max_ns as f64 / 1000.0
    }

    pub fn percentiles(&self) -> Percentiles {
        if self.count == 0 {
            return Percentiles::default();
        }
        Percentiles {
            count: self.count,
            p50_us: self.quantile_us(0.5),
            p99_us: self.quantile_us(0.99),
            p999_us: self.quantile_us(0.999),
            max_us: self.max_ns as f64 / 1000.0,
        }
    }
}

/// Per-loop counters.
#[derive(Default)]
pub struct LoopStats {
    /// Wake-up time minus deadline (real time only).
    pub lateness: Histogram,
    /// Work per period: read → control → write → log push.
    pub compute: Histogram,
    /// Periods whose work ended after the next deadline.
    pub overruns: u64,
    /// Times the deadline was reset because the loop fell more than 10 periods behind.
    pub resyncs: u64,
}

impl LoopStats {
    pub fn summary(&self) -> StatsSummary {
        StatsSummary {
            lateness: self.lateness.percentiles(),
            compute: self.compute.percentiles(),
            overruns: self.overruns,
            resyncs: self.resyncs,
        }
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StatsSummary {
    pub lateness: Percentiles,
    pub compute: Percentiles,
    pub overruns: u64,
    pub resyncs: u64,
}

impl std::fmt::Display for StatsSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let l = &self.lateness;
        let c = &self.compute;
        write!(
            f,
            "lateness p50 {:.0} µs p99 {:.0} µs p99.9 {:.0} µs max {:.1} µs; compute p50 {:.0} µs p99 {:.0} µs max {:.1} µs; overruns {}; resyncs {}",
            l.p50_us, l.p99_us, l.p999_us, l.max_us, c.p50_us, c.p99_us, c.max_us, self.overruns, self.resyncs
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_distribution() {
        let mut h = Histogram::default();
        for us in 0..1000 {
            h.record_ns(us * 1000 + 500);
        }
        h.record_ns(50_000_000); // overflow bin
        let p = h.percentiles();
        assert_eq!(p.count, 1001);
        assert_eq!(p.p50_us, 501.0);
        assert_eq!(p.p99_us, 991.0);
        assert_eq!(p.max_us, 50_000.0);
    }
}
