//! A command's failure and the exit code it maps to.

/// A failure, with the exit code it maps to.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

impl Failure {
    pub fn input(message: impl ToString) -> Self {
        Failure {
            code: 2,
            message: message.to_string(),
        }
    }
    pub fn output(message: impl ToString) -> Self {
        Failure {
            code: 1,
            message: message.to_string(),
        }
    }
    /// A run or study that could not go on: exit 1 if the plant was lost (a plant in another
    /// process that cannot be reached or stopped answering), else 2 (what was asked does not fit).
    pub fn run(e: impl std::error::Error + 'static) -> Self {
        let chain = std::iter::successors(Some(&e as &(dyn std::error::Error + 'static)), |e| {
            e.source()
        });
        let lost = chain
            .into_iter()
            .any(|e| e.is::<mj_ilc::plant::PlantLost>());
        Failure {
            code: if lost { 1 } else { 2 },
            message: e.to_string(),
        }
    }
}
