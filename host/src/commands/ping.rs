//! `opof-host ping`: the brokered workers that answer.

use opof_sdk::Result;

use crate::cli::shared::AuthArgs;

/// Ask the broker which workers answer: their slots and domain plugins.
#[derive(clap::Args, Debug)]
pub struct PingArgs {
    /// The broker: nats://HOST:PORT (tls://HOST:PORT with TLS).
    #[arg(long, value_name = "URL")]
    pub broker: String,
    #[command(flatten)]
    pub auth: AuthArgs,
    /// How long to wait for the broker and the workers' answers, in seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0)]
    pub broker_timeout: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

impl PingArgs {
    /// The workers that answered, one line each (or JSON).
    pub fn run(self) -> Result<String> {
        let settings = self.auth.settings(self.broker, self.broker_timeout)?;
        let hellos = crate::broker::dispatch::list_workers(&settings)?;
        if self.json {
            return Ok(serde_json::to_string(&hellos).expect("plain data") + "\n");
        }
        let slots = crate::broker::total_slots(&hellos);
        let mut out = format!(
            "{} worker(s), {slots} slot(s) on {}\n",
            hellos.len(),
            settings.shown_url()
        );
        for hello in &hellos {
            let plugins: Vec<String> = (hello.plugins.iter())
                .map(|(p, v)| format!("{p}@{v}"))
                .collect();
            out.push_str(&format!(
                "  {}: {} slot(s), {}\n",
                hello.worker,
                hello.slots,
                plugins.join(", ")
            ));
        }
        Ok(out)
    }
}
