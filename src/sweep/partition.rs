//! One task's share of a sweep.

/// One task's share of a sweep: the cases with id ≡ `index` (mod `count`), as a Slurm array
/// task, a GNU parallel job or a Kubernetes indexed job runs them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Partition {
    index: usize,
    count: usize,
}

/// `index` or `count` out of range.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("index {index} of count {count}: expected a count >= 1 and an index from 0 to count - 1")]
pub struct PartitionError {
    /// The index given.
    pub index: usize,
    /// The count given.
    pub count: usize,
}

impl Partition {
    /// Every case.
    pub const ALL: Partition = Partition { index: 0, count: 1 };

    /// Task `index` of `count`.
    ///
    /// # Errors
    /// `count` is 0 or `index` ≥ `count`.
    pub fn new(index: usize, count: usize) -> Result<Partition, PartitionError> {
        if count == 0 || index >= count {
            Err(PartitionError { index, count })
        } else {
            Ok(Partition { index, count })
        }
    }

    /// Whether case `id` is this task's.
    pub fn owns(self, id: usize) -> bool {
        id % self.count == self.index
    }

    /// The task's index.
    pub fn index(self) -> usize {
        self.index
    }

    /// The number of tasks.
    pub fn count(self) -> usize {
        self.count
    }
}

#[cfg(test)]
mod tests {
    use super::Partition;

    #[test]
    fn partitions_cover_every_id_once() {
        let parts: Vec<Partition> = (0..3).map(|i| Partition::new(i, 3).unwrap()).collect();
        for id in 0..20 {
            assert_eq!(parts.iter().filter(|p| p.owns(id)).count(), 1);
        }
        assert!(Partition::new(3, 3).is_err());
        assert!(Partition::new(0, 0).is_err());
    }
}
