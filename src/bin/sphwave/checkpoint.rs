//! The run checkpoint `OUT/checkpoint.bin` of `sphwave run --checkpoint-interval` (and of an
//! interrupted run), read back by `sphwave resume OUT`: the case as it was run (its text, its
//! folder, the `--end-time` given), the checkpoint interval, the output counters, the gauge
//! records so far and the solver state ([`sphwave::solver::Solver::save_state`]). Layout in
//! `docs/checkpoint.md` ("The run checkpoint"); little-endian, CRC-32 at the end.

use std::path::PathBuf;

/// The file name in the output folder.
pub const FILE: &str = "checkpoint.bin";

/// The first 8 bytes.
const MAGIC: [u8; 8] = *b"SPHWRUN\0";

/// The layout version.
const VERSION: u32 = 1;

/// The run as it was started: what `resume` needs to build the same solver.
#[derive(Debug, Clone)]
pub struct RunRecord {
    /// The case file's text (the built-in default case's when none was given).
    pub case_text: String,
    /// The case file as given on the command line (empty for the built-in case).
    pub case_path: String,
    /// The case file's folder (relative paths in the case are taken from there).
    pub base: PathBuf,
    /// The `--end-time` of the command line, if given.
    pub end_time: Option<f64>,
    /// `--checkpoint-interval` (s), if given.
    pub interval: Option<f64>,
}

/// Where the run's outputs stand at the checkpoint.
#[derive(Debug, Clone, Copy)]
pub struct Counters {
    /// The origin of the output times (s).
    pub origin: f64,
    /// The time of the next VTK snapshot (s).
    pub next_vtk: f64,
    /// The index of the next VTK snapshot.
    pub vtk_index: u64,
    /// The time of the next checkpoint (s).
    pub next_checkpoint: f64,
}

/// A decoded run checkpoint.
#[derive(Debug, Clone)]
pub struct Saved {
    /// The run.
    pub run: RunRecord,
    /// The output counters.
    pub counters: Counters,
    /// The gauge sample times (s).
    pub times: Vec<f64>,
    /// The gauge columns.
    pub columns: Vec<Vec<f64>>,
    /// The solver checkpoint.
    pub solver: Vec<u8>,
}

fn put_str(b: &mut Vec<u8>, s: &str) {
    b.extend_from_slice(&(s.len() as u64).to_le_bytes());
    b.extend_from_slice(s.as_bytes());
}

fn put_opt(b: &mut Vec<u8>, v: Option<f64>) {
    b.push(u8::from(v.is_some()));
    b.extend_from_slice(&v.unwrap_or(0.0).to_le_bytes());
}

/// The bytes of a run checkpoint.
pub fn encode(
    run: &RunRecord,
    c: &Counters,
    times: &[f64],
    columns: &[&[f64]],
    solver: &[u8],
) -> Vec<u8> {
    let mut b = Vec::with_capacity(solver.len() + 8 * times.len() * (columns.len() + 1) + 4096);
    b.extend_from_slice(&MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    put_str(&mut b, &run.case_text);
    put_str(&mut b, &run.case_path);
    put_str(&mut b, &run.base.to_string_lossy());
    put_opt(&mut b, run.end_time);
    put_opt(&mut b, run.interval);
    for v in [c.origin, c.next_vtk] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&c.vtk_index.to_le_bytes());
    b.extend_from_slice(&c.next_checkpoint.to_le_bytes());
    b.extend_from_slice(&(times.len() as u64).to_le_bytes());
    b.extend_from_slice(&(columns.len() as u64).to_le_bytes());
    for col in std::iter::once(times).chain(columns.iter().copied()) {
        for v in col {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    b.extend_from_slice(&(solver.len() as u64).to_le_bytes());
    b.extend_from_slice(solver);
    let crc = crc32fast::hash(&b);
    b.extend_from_slice(&crc.to_le_bytes());
    b
}

/// A reader that fails, naming the field, past the end.
struct Cursor<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: u64, what: &str) -> Result<&'a [u8], String> {
        let left = (self.b.len() - self.pos) as u64;
        if n > left {
            return Err(format!("{what}: {n} bytes wanted, {left} left"));
        }
        let s = &self.b[self.pos..self.pos + n as usize];
        self.pos += n as usize;
        Ok(s)
    }
    fn u64(&mut self, what: &str) -> Result<u64, String> {
        let mut a = [0u8; 8];
        a.copy_from_slice(self.take(8, what)?);
        Ok(u64::from_le_bytes(a))
    }
    fn f64(&mut self, what: &str) -> Result<f64, String> {
        self.u64(what).map(f64::from_bits)
    }
    fn str(&mut self, what: &str) -> Result<String, String> {
        let n = self.u64(what)?;
        String::from_utf8(self.take(n, what)?.to_vec()).map_err(|_| format!("{what}: not UTF-8"))
    }
    fn opt(&mut self, what: &str) -> Result<Option<f64>, String> {
        let flag = self.take(1, what)?[0];
        let v = self.f64(what)?;
        match flag {
            0 => Ok(None),
            1 => Ok(Some(v)),
            f => Err(format!("{what}: flag {f}")),
        }
    }
    fn f64s(&mut self, n: u64, what: &str) -> Result<Vec<f64>, String> {
        let bytes = n
            .checked_mul(8)
            .ok_or_else(|| format!("{what}: {n} values"))?;
        Ok(self
            .take(bytes, what)?
            .chunks_exact(8)
            .map(|c| {
                let mut a = [0u8; 8];
                a.copy_from_slice(c);
                f64::from_le_bytes(a)
            })
            .collect())
    }
}

/// Decodes a run checkpoint; the error says what is wrong (not a checkpoint, truncated,
/// corrupted, another version).
pub fn decode(b: &[u8]) -> Result<Saved, String> {
    if b.len() < 12 || b[..8] != MAGIC {
        if b.len() < 12 && !b.is_empty() && MAGIC.starts_with(&b[..b.len().min(8)]) {
            return Err(format!("truncated: {} bytes", b.len()));
        }
        return Err("not a sphwave run checkpoint (it does not start with \"SPHWRUN\")".into());
    }
    let mut v = [0u8; 4];
    v.copy_from_slice(&b[8..12]);
    let version = u32::from_le_bytes(v);
    if version != VERSION {
        return Err(format!(
            "run checkpoint version {version}: this build of sphwave reads version {VERSION}"
        ));
    }
    if b.len() < 16 {
        return Err(format!("truncated: {} bytes", b.len()));
    }
    let body = b.len() - 4;
    let mut c = [0u8; 4];
    c.copy_from_slice(&b[body..]);
    let (stored, computed) = (u32::from_le_bytes(c), crc32fast::hash(&b[..body]));
    if stored != computed {
        return Err(format!(
            "truncated or corrupted: the contents have CRC-32 {computed:#010x}, the file ends \
             with {stored:#010x}"
        ));
    }
    let mut r = Cursor {
        b: &b[..body],
        pos: 12,
    };
    let run = RunRecord {
        case_text: r.str("case text")?,
        case_path: r.str("case path")?,
        base: PathBuf::from(r.str("case folder")?),
        end_time: r.opt("end time")?,
        interval: r.opt("checkpoint interval")?,
    };
    let counters = Counters {
        origin: r.f64("output origin")?,
        next_vtk: r.f64("next snapshot time")?,
        vtk_index: r.u64("next snapshot index")?,
        next_checkpoint: r.f64("next checkpoint time")?,
    };
    let rows = r.u64("gauge rows")?;
    let cols = r.u64("gauge columns")?;
    let times = r.f64s(rows, "gauge times")?;
    let columns = (0..cols)
        .map(|_| r.f64s(rows, "gauge column"))
        .collect::<Result<Vec<_>, _>>()?;
    let n = r.u64("solver state length")?;
    let solver = r.take(n, "solver state")?.to_vec();
    if r.pos != body {
        return Err(format!("{} bytes after the solver state", body - r.pos));
    }
    Ok(Saved {
        run,
        counters,
        times,
        columns,
        solver,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<u8> {
        let run = RunRecord {
            case_text: "name = \"x\"\n".into(),
            case_path: "cases/x.toml".into(),
            base: PathBuf::from("cases"),
            end_time: Some(0.3),
            interval: None,
        };
        let c = Counters {
            origin: 0.0,
            next_vtk: 0.8,
            vtk_index: 1,
            next_checkpoint: 0.4,
        };
        let col = [f64::NAN, 0.25];
        encode(&run, &c, &[0.0, 0.02], &[&col], b"solver")
    }

    #[test]
    fn round_trip_bit_for_bit() {
        let s = decode(&sample()).unwrap();
        assert_eq!(s.run.case_path, "cases/x.toml");
        assert_eq!(s.run.end_time, Some(0.3));
        assert_eq!(s.run.interval, None);
        assert_eq!(s.counters.vtk_index, 1);
        assert_eq!(s.times, vec![0.0, 0.02]);
        assert!(s.columns[0][0].is_nan());
        assert_eq!(s.columns[0][1], 0.25);
        assert_eq!(s.solver, b"solver");
    }

    #[test]
    fn truncated_corrupted_and_foreign_files_are_refused() {
        let b = sample();
        for cut in [0, 4, 11, 20, b.len() - 1] {
            assert!(decode(&b[..cut]).is_err(), "cut at {cut}");
        }
        let mut c = b.clone();
        c[30] ^= 1;
        assert!(decode(&c).unwrap_err().contains("corrupted"));
        assert!(
            decode(b"time_s,eta\n")
                .unwrap_err()
                .contains("not a sphwave")
        );
    }
}
