//! `wobble capabilities`: which analysis takes which model variant, and which face offers
//! it — the library's one declaration (`wobble::capability`), printed.

use anyhow::Result;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print the table as JSON (per analysis: variants — model, trucks, controller form —
    /// → true or the reason; faces → the entry and the variants the face cannot give, or
    /// the reason).
    #[arg(long, conflicts_with = "markdown")]
    pub json: bool,
    /// Print docs/capabilities.md (Markdown).
    #[arg(long)]
    pub markdown: bool,
}

pub fn run(a: Args) -> Result<()> {
    if a.json {
        outln!(
            "{}",
            serde_json::to_string_pretty(&wobble::capability::to_json())?
        );
    } else {
        // Markdown is the plain-text table too: readable in a terminal as it is
        let md = wobble::capability::markdown();
        if a.markdown {
            out!("{md}");
        } else {
            outln!(
                "{}",
                md.split_once("\n\n")
                    .map_or(md.as_str(), |(_, t)| t)
                    .trim_end()
            );
        }
    }
    Ok(())
}
