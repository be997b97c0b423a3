//! Domains whose spec names code to run: a Python domain's `py[MODULE:CLASS, ...]`
//! imports `MODULE` and runs `CLASS`. Typed by the user, such a spec is the user's
//! choice; read from a file anyone may hand over (a run directory's `config.json`, a
//! checkpoint's header), it would run whatever the file names. A recorded spec of
//! this kind is therefore opened only when the user named the same code themselves
//! (`--domain`, or `domain=` in Python).

use opof_sdk::{Error, Result, Spec};

/// The domain names whose first argument (or `class=`) names code to import.
const CODE_DOMAINS: &[&str] = &["py"];

/// The code a domain spec names (`MODULE:CLASS`), if it is of a kind that names code.
pub fn code_named(spec: &Spec) -> Option<String> {
    if !CODE_DOMAINS.contains(&spec.name.as_str()) {
        return None;
    }
    let class = (spec.args.iter().find(|a| a.key.as_deref() == Some("class")))
        .or_else(|| spec.args.iter().find(|a| a.key.is_none()));
    Some(class.map_or_else(String::new, |a| a.value.to_string()))
}

/// Refuses the recorded domain `spec` (the text `text`) if it names code that none of
/// the `trusted` specs (those the user typed, resolved) names.
pub fn check_recorded(text: &str, spec: &Spec, trusted: &[Spec]) -> Result<()> {
    let Some(code) = code_named(spec) else {
        return Ok(());
    };
    if trusted
        .iter()
        .any(|t| code_named(t).as_ref() == Some(&code))
    {
        return Ok(());
    }
    Err(Error::new(format!(
        "the recorded domain {text} runs the Python code {code} that the file names: if you trust it, name it yourself (--domain '{text}', or domain= in Python)"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> Spec {
        Spec::parse(text).unwrap()
    }

    fn check(text: &str, trusted: &[Spec]) -> Result<()> {
        check_recorded(text, &spec(text), trusted)
    }

    #[test]
    fn a_recorded_python_domain_needs_the_same_code_named_by_the_user() {
        let recorded = "py[evilmod:Evil, 5]";
        assert!(check("RandomWalk2D[5]", &[]).is_ok());
        let message = check(recorded, &[]).unwrap_err().to_string();
        assert!(
            message.contains("--domain 'py[evilmod:Evil, 5]'"),
            "{message}"
        );
        assert!(check(recorded, &[spec("py[class=evilmod:Evil, 7]")]).is_ok());
        assert!(check(recorded, &[spec("py[good:Good, 5]")]).is_err());
        assert!(check(recorded, &[spec("RandomWalk2D[5]")]).is_err());
    }
}
