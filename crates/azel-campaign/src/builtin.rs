//! The campaign files of `scenarios/` built into the library, listed by
//! `azel scenarios` beside the scenarios.

/// One built-in campaign: its file, embedded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BuiltinCampaign {
    /// The name used on the command line (equal to the file's `name`).
    pub name: &'static str,
    /// One line saying what it measures (equal to the file's `description`).
    pub description: &'static str,
    /// The file's path in the repository.
    pub path: &'static str,
    /// The file's text, as written.
    pub text: &'static str,
}

impl BuiltinCampaign {
    /// Loads and resolves the campaign (`runs` overrides its run count).
    pub fn load(&self, runs: Option<u64>) -> Result<crate::Campaign, crate::CampaignError> {
        crate::spec::load_str(self.text, &format!("builtin:{}", self.name), None, runs)
    }
}

static BUILTINS: &[BuiltinCampaign] = &[BuiltinCampaign {
    name: "paper-robustness",
    description: "Campaign: cascade vs friction compensation on the LuGre plant under (15); +-30% friction, +-10% inertia, +-20% gyro bandwidth",
    path: "scenarios/paper-robustness.toml",
    text: include_str!("../../../scenarios/paper-robustness.toml"),
}];

/// All built-in campaigns.
pub fn builtins() -> &'static [BuiltinCampaign] {
    BUILTINS
}

/// The built-in campaign called `name`.
pub fn builtin(name: &str) -> Option<&'static BuiltinCampaign> {
    BUILTINS.iter().find(|b| b.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_loads_and_matches_its_entry() {
        for b in builtins() {
            let c = b.load(None).unwrap_or_else(|e| panic!("{}: {e}", b.name));
            assert_eq!(c.file.name, b.name);
            assert_eq!(c.file.description, b.description);
            assert!(c.file.runs >= 1000);
            assert_eq!(c.controllers.len(), 2);
            // 2 axes x 2 directions x 4 + 2 x 2 LuGre + 4 inertias + gyro.
            assert_eq!(c.dispersed.len(), 16 + 4 + 4 + 1);
        }
    }
}
