//! Problem lists: generated deterministically from a seed, read from a JSON Lines file
//! of the user's own instances, or read from the original package's instance files.

use std::{
    io::{BufRead, Read},
    path::Path,
};

use opof_sdk::{
    bail,
    rand::{rngs::SmallRng, SeedableRng},
    util::seed,
    Error, Problem, Result, Split,
};

use crate::{
    grid::{Grid, GridLine},
    pickle,
};

/// The `train` and `test` problems of a domain instance.
pub struct Splits {
    /// Training problems.
    pub train: Vec<Problem>,
    /// Evaluation problems, in order.
    pub test: Vec<Problem>,
}

impl Splits {
    /// The list of a split.
    pub fn get(&self, split: Split) -> &[Problem] {
        match split {
            Split::Train => &self.train,
            Split::Test => &self.test,
        }
    }
}

/// `count` instances per split from `generate`, instance `i` of a split seeded by
/// `(data_seed, split, i)`, so every list is reproducible and independent of the others.
pub fn generated(
    count: usize,
    data_seed: u64,
    stream: &str,
    generate: impl Fn(&mut SmallRng) -> Grid,
) -> Splits {
    let list = |split: Split| -> Vec<Problem> {
        (0..count as u64)
            .map(|i| {
                let label = format!("{stream}/{}", split.as_str());
                let mut rng = SmallRng::seed_from_u64(seed::derive(data_seed, &label, i));
                generate(&mut rng).to_problem(i)
            })
            .collect()
    };
    Splits {
        train: list(Split::Train),
        test: list(Split::Test),
    }
}

/// `count` instances per split as the original's dataset script made them on a pool
/// of `workers` processes (`docs/original/grid2d.md` §1.1): worker `w` of a split makes
/// every `workers`-th
/// instance, starting at `w`, with its own instance stream `(data_seed, split, w)`,
/// while every worker of both splits draws from one shared candidate stream
/// `(data_seed, "points")`. That replay is what makes the shipped splits repeat
/// their start/goal pairs within and across splits.
pub fn pooled(
    count: usize,
    data_seed: u64,
    workers: usize,
    stream: &str,
    generate: impl Fn(&mut SmallRng, &mut SmallRng) -> Grid,
) -> Splits {
    assert!(workers >= 1, "a pool has at least one worker");
    let points_seed = seed::derive(data_seed, &format!("{stream}/points"), 0);
    let list = |split: Split| -> Vec<Problem> {
        let label = format!("{stream}/{}/pool", split.as_str());
        let mut slots: Vec<Option<Grid>> = (0..count).map(|_| None).collect();
        for w in 0..workers.min(count) {
            let mut own = SmallRng::seed_from_u64(seed::derive(data_seed, &label, w as u64));
            let mut points = SmallRng::seed_from_u64(points_seed);
            for slot in slots.iter_mut().skip(w).step_by(workers) {
                *slot = Some(generate(&mut own, &mut points));
            }
        }
        slots
            .into_iter()
            .enumerate()
            .map(|(i, grid)| grid.expect("every slot has a worker").to_problem(i as u64))
            .collect()
    };
    Splits {
        train: list(Split::Train),
        test: list(Split::Test),
    }
}

/// The most instances a split may hold, generated or read.
pub const MAX_INSTANCES: usize = 1_000_000;

/// The most board cells (instances × size²) generated per split: every instance is
/// held in memory.
pub const MAX_GENERATED_CELLS: usize = 1 << 28;

/// The longest line of an instance file.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Instances from a JSON Lines file, one per line (blank lines skipped). A line's
/// optional `"split"` puts it in `train` or `test`; without it, it is in both. Every
/// instance must have the domain's `size`.
pub fn from_file(path: &Path, size: usize) -> Result<Splits> {
    let file = std::fs::File::open(path)
        .map_err(|e| Error::new(format!("cannot read instance file {}: {e}", path.display())))?;
    read_lines(std::io::BufReader::new(file), size).map_err(|e| e.context(path.display()))
}

/// [`from_file`] on text already read.
pub fn parse_lines(text: &str, size: usize) -> Result<Splits> {
    read_lines(text.as_bytes(), size)
}

/// [`from_file`] on any reader: line by line, each line read only up to the limit
/// ([`MAX_LINE_BYTES`]), so that a file without line breaks (`/dev/zero`) is refused
/// at once.
pub fn read_lines(mut input: impl BufRead, size: usize) -> Result<Splits> {
    let mut lists = Splits {
        train: Vec::new(),
        test: Vec::new(),
    };
    let mut bytes = Vec::new();
    for number in 1.. {
        let at = |e: Error| e.context(format!("line {number}"));
        bytes.clear();
        (&mut input)
            .take(MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', &mut bytes)
            .map_err(|e| at(Error::new(format!("cannot read it ({e})"))))?;
        if bytes.is_empty() {
            break;
        }
        if bytes.len() > MAX_LINE_BYTES {
            return Err(at(Error::new(format!(
                "a line longer than the limit of {} KiB",
                MAX_LINE_BYTES >> 10
            ))));
        }
        let line = std::str::from_utf8(&bytes)
            .map_err(|e| at(Error::new(format!("not UTF-8 text ({e})"))))?
            .trim();
        if line.is_empty() {
            continue;
        }
        if lists.train.len().max(lists.test.len()) == MAX_INSTANCES {
            return Err(at(Error::new(format!(
                "more than {MAX_INSTANCES} instances in a split"
            ))));
        }
        let parsed: GridLine = serde_json::from_str(line)
            .map_err(|e| at(Error::new(format!("not a grid instance ({e})"))))?;
        if parsed.size != size {
            return Err(at(Error::new(format!(
                "an instance of size {} in a domain of size {size}",
                parsed.size
            ))));
        }
        let grid = Grid::from_line(&parsed).map_err(at)?;
        let splits: &[Split] = match parsed.split.as_deref() {
            None => &[Split::Train, Split::Test],
            Some("train") => &[Split::Train],
            Some("test") => &[Split::Test],
            Some(other) => {
                return Err(at(Error::new(format!(
                    "unknown split '{other}': use train or test"
                ))))
            }
        };
        for &split in splits {
            let list = match split {
                Split::Train => &mut lists.train,
                Split::Test => &mut lists.test,
            };
            list.push(grid.to_problem(list.len() as u64));
        }
    }
    for split in [Split::Train, Split::Test] {
        if lists.get(split).is_empty() {
            bail!("no {} instance in the file", split.as_str());
        }
    }
    Ok(lists)
}

/// The original package's instances of one domain and size: the files
/// `DIR/datasets/FOLDER/SIZE/{train,test}/*.pt` in name order (`docs/original/grid2d.md`
/// §1.2), where DIR is what `scripts/fetch-original.sh` prints and FOLDER is
/// `random_walk2d` or `maze2d`.
pub fn original(dir: &Path, folder: &str, size: usize) -> Result<Splits> {
    let list = |split: Split| -> Result<Vec<Problem>> {
        let split_dir = dir
            .join("datasets")
            .join(folder)
            .join(size.to_string())
            .join(split.as_str());
        let entries = std::fs::read_dir(&split_dir).map_err(|e| {
            Error::new(format!(
                "cannot read {} ({e}): give original= the folder plugins/grid2d/scripts/fetch-original.sh prints (the original has sizes 5, 11, 15, ..., 51)",
                split_dir.display()
            ))
        })?;
        let mut files: Vec<std::path::PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "pt"))
            .collect();
        files.sort();
        if files.is_empty() {
            bail!("{} holds no instance file (*.pt)", split_dir.display());
        }
        if files.len() > MAX_INSTANCES {
            bail!(
                "{} holds more than {MAX_INSTANCES} instances",
                split_dir.display()
            );
        }
        files
            .iter()
            .enumerate()
            .map(|(i, file)| {
                original_instance(file, size)
                    .map(|grid| grid.to_problem(i as u64))
                    .map_err(|e| e.context(file.display()))
            })
            .collect()
    };
    Ok(Splits {
        train: list(Split::Train)?,
        test: list(Split::Test)?,
    })
}

/// One original instance file as a grid of `size`.
fn original_instance(file: &Path, size: usize) -> Result<Grid> {
    let mut bytes = Vec::new();
    std::fs::File::open(file)
        .and_then(|f| {
            f.take(pickle::MAX_FILE_BYTES as u64 + 1)
                .read_to_end(&mut bytes)
        })
        .map_err(|e| Error::new(format!("cannot read it ({e})")))?;
    let read = pickle::instance(&bytes)?;
    if read.shape != [size, size] {
        bail!(
            "a board of {}×{} in a domain of size {size}",
            read.shape[0],
            read.shape[1]
        );
    }
    let cell = |p: [i64; 2]| -> Result<[usize; 2]> {
        match (usize::try_from(p[0]), usize::try_from(p[1])) {
            (Ok(r), Ok(c)) => Ok([r, c]),
            _ => bail!("a start or goal off the board"),
        }
    };
    Grid::from_line(&GridLine {
        size,
        obstacles: read
            .board
            .chunks(size)
            .map(|row| row.iter().map(|&v| u8::from(v != 0)).collect())
            .collect(),
        start: cell(read.start)?,
        goal: cell(read.goal)?,
        split: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINE: &str =
        r#"{"size": 2, "obstacles": [[0, 0], [0, 1]], "start": [0, 0], "goal": [1, 0]}"#;

    #[test]
    fn lines_without_split_go_to_both() {
        let text = format!("{LINE}\n\n{}\n", LINE.replace('}', r#", "split": "test"}"#));
        let lists = parse_lines(&text, 2).unwrap();
        assert_eq!((lists.train.len(), lists.test.len()), (1, 2));
        assert_eq!(lists.test[1].id, 1);
    }

    #[test]
    fn bad_lines_are_reported_with_their_number() {
        let msg = |text: &str| parse_lines(text, 2).err().unwrap().to_string();
        assert!(msg(&format!("{LINE}\n{{\"size\": 2")).starts_with("line 2: not a grid instance"));
        assert!(msg(&LINE.replace("[1, 0]", "[1, 1]"))
            .starts_with("line 1: goal (1, 1) is on a blocked cell"));
        assert!(msg(&LINE.replace("\"size\": 2", "\"size\": 3"))
            .contains("size 3 in a domain of size 2"));
        assert_eq!(
            msg(&LINE.replace('}', r#", "split": "train"}"#)),
            "no test instance in the file"
        );
    }

    #[test]
    fn generated_lists_are_reproducible() {
        let gen = |rng: &mut SmallRng| crate::generate::random_obstacles(5, 2, rng);
        let a = generated(20, 4, "rw", gen);
        let b = generated(20, 4, "rw", gen);
        assert_eq!(a.train, b.train);
        assert_ne!(a.train, a.test);
        assert_ne!(generated(20, 5, "rw", gen).test, a.test);
    }
}
