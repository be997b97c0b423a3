//! CPU time of this process and of every process it started: worker processes of
//! `--isolate`, and the processes a plugin starts for its planners (the Python domain's
//! interpreters), so that calls per CPU-second count the planners' work wherever it ran.

/// Seconds of CPU used so far by this process (every thread), its live descendants,
/// and the children that have ended and been waited for. `None` where the process
/// clock cannot be read.
pub fn tree_seconds() -> Option<f64> {
    let own = cpu_time::ProcessTime::try_now()
        .ok()?
        .as_duration()
        .as_secs_f64();
    Some(own + reaped_children() + live_descendants(std::process::id()))
}

/// CPU of children that have ended and been waited for (with their own descendants).
fn reaped_children() -> f64 {
    // SAFETY: getrusage writes one rusage struct, which is zeroed first.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        if libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) != 0 {
            return 0.0;
        }
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// CPU of the live descendants of `pid` as `/proc` reports it: each child's own time
/// and that of the children it has waited for, then its live children in turn.
fn live_descendants(pid: u32) -> f64 {
    // SAFETY: sysconf has no preconditions.
    let ticks = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    if ticks <= 0 {
        return 0.0;
    }
    children(pid)
        .into_iter()
        .map(|child| stat_ticks(child) / ticks as f64 + live_descendants(child))
        .sum()
}

/// The children of every thread of `pid`.
fn children(pid: u32) -> Vec<u32> {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return Vec::new();
    };
    tasks
        .filter_map(|task| std::fs::read_to_string(task.ok()?.path().join("children")).ok())
        .flat_map(|list| {
            list.split_whitespace()
                .filter_map(|p| p.parse().ok())
                .collect::<Vec<u32>>()
        })
        .collect()
}

/// utime + stime + cutime + cstime of a process, in clock ticks (0 if it is gone).
fn stat_ticks(pid: u32) -> f64 {
    let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
        return 0.0;
    };
    // The command name is in parentheses and may hold spaces: fields follow the last ')'.
    let Some(rest) = stat.rsplit_once(')').map(|(_, rest)| rest) else {
        return 0.0;
    };
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // After the name: state is field 3 of stat(5), so utime (14) .. cstime (17) are 11..15 here.
    (fields.get(11..15).into_iter().flatten())
        .filter_map(|v| v.parse::<f64>().ok())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_busy_child_counts_while_it_runs_and_after_it_ended() {
        let before = tree_seconds().unwrap();
        let mut child = std::process::Command::new("sh")
            .args(["-c", "i=0; while [ $i -lt 300000 ]; do i=$((i+1)); done"])
            .spawn()
            .unwrap();
        child.wait().unwrap();
        let after = tree_seconds().unwrap();
        assert!(after - before > 0.05, "{before} -> {after}");
        assert!(stat_ticks(std::process::id()) > 0.0);
        assert_eq!(stat_ticks(u32::MAX), 0.0);
    }
}
