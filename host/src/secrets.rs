//! Secrets kept out of what the host writes and prints: the broker password of
//! `--password` and the one a URL may carry (`nats://user:password@host`). The run
//! directory's `config.json`, messages and logs get the redacted forms; the
//! connection itself gets the real ones.

/// What stands in for a secret.
pub const REDACTED: &str = "***";

/// The flags whose value is a secret.
const SECRET_FLAGS: &[&str] = &["--password"];

/// `url` with the password of its `user:password@` part replaced by [`REDACTED`];
/// any other text unchanged.
pub fn redact_url(url: &str) -> String {
    let Some(scheme_end) = url.find("://").map(|at| at + 3) else {
        return url.to_string();
    };
    let authority_end = url[scheme_end..]
        .find(['/', '?', '#'])
        .map_or(url.len(), |at| scheme_end + at);
    let authority = &url[scheme_end..authority_end];
    let Some(at) = authority.rfind('@') else {
        return url.to_string();
    };
    let Some(colon) = authority[..at].find(':') else {
        return url.to_string();
    };
    format!(
        "{}{}:{REDACTED}{}",
        &url[..scheme_end],
        &authority[..colon],
        &url[scheme_end + at..]
    )
}

/// A command line with the value of every secret flag (`--password P`,
/// `--password=P`) and the password of every URL replaced by [`REDACTED`].
pub fn redact_argv(argv: &[String]) -> Vec<String> {
    let mut out = Vec::with_capacity(argv.len());
    let mut secret_next = false;
    for arg in argv {
        if std::mem::take(&mut secret_next) {
            out.push(REDACTED.to_string());
            continue;
        }
        if SECRET_FLAGS.contains(&arg.as_str()) {
            secret_next = true;
            out.push(arg.clone());
            continue;
        }
        match SECRET_FLAGS
            .iter()
            .find(|flag| arg.strip_prefix(**flag).is_some_and(|r| r.starts_with('=')))
        {
            Some(flag) => out.push(format!("{flag}={REDACTED}")),
            None => out.push(redact_url(arg)),
        }
    }
    out
}

/// Whether the command line gives a secret as a flag, where other users of the
/// machine can read it (`ps`, `/proc/PID/cmdline`).
pub fn on_command_line(argv: &[String]) -> bool {
    argv.iter().any(|arg| {
        SECRET_FLAGS
            .iter()
            .any(|flag| arg == flag || arg.starts_with(&format!("{flag}=")))
    }) || argv.iter().any(|arg| redact_url(arg) != *arg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(line: &str) -> Vec<String> {
        line.split(' ').map(String::from).collect()
    }

    #[test]
    fn a_url_keeps_everything_but_its_password() {
        assert_eq!(
            redact_url("nats://alice:s3cr:t@broker:4222/x?y"),
            "nats://alice:***@broker:4222/x?y"
        );
        assert_eq!(redact_url("tls://h:4222"), "tls://h:4222");
        assert_eq!(redact_url("nats://token@h:4222"), "nats://token@h:4222");
        assert_eq!(redact_url("no url at all"), "no url at all");
        assert_eq!(redact_url("nats://h/a:b@c"), "nats://h/a:b@c");
    }

    #[test]
    fn a_command_line_loses_its_passwords_and_nothing_else() {
        let argv = args(
            "opof-host train --broker nats://u:pw@h:4222 --user u --password hunter2 --seed 3",
        );
        assert_eq!(
            redact_argv(&argv),
            args("opof-host train --broker nats://u:***@h:4222 --user u --password *** --seed 3")
        );
        assert_eq!(
            redact_argv(&args("x --password=hunter2 --passwords y")),
            args("x --password=*** --passwords y")
        );
        assert!(on_command_line(&args("x --password=a")));
        assert!(on_command_line(&args("x --broker nats://u:p@h")));
        assert!(!on_command_line(&args("x --user u --broker nats://h")));
    }
}
