//! A receiving end that spins before it sleeps: the hand-off between workers and the
//! learner.

use std::sync::mpsc::Receiver;

/// A receiving end that spins for a while before it sleeps, adapting how long: a
/// worker and the learner hand messages back and forth once per call, and with fast
/// planners waking a sleeping thread costs more than the call itself. When messages
/// keep arriving while it spins, it spins up to [`Inbox::MAX_SPINS`] times; when it
/// keeps having to sleep anyway (slow planners), it soon stops spinning, so it does
/// not steal a core from the planners.
pub(super) struct Inbox<T> {
    receiver: Receiver<T>,
    spins: u32,
}

impl<T> Inbox<T> {
    const MAX_SPINS: u32 = 20_000;
    const MIN_SPINS: u32 = 16;

    pub(super) fn new(receiver: Receiver<T>) -> Self {
        Inbox {
            receiver,
            spins: Self::MAX_SPINS,
        }
    }

    pub(super) fn recv(&mut self) -> Result<T, std::sync::mpsc::RecvError> {
        use std::sync::mpsc::TryRecvError;
        for _ in 0..self.spins {
            match self.receiver.try_recv() {
                Ok(message) => {
                    self.spins = (self.spins * 2).min(Self::MAX_SPINS);
                    return Ok(message);
                }
                Err(TryRecvError::Disconnected) => return Err(std::sync::mpsc::RecvError),
                Err(TryRecvError::Empty) => std::hint::spin_loop(),
            }
        }
        self.spins = (self.spins / 2).max(Self::MIN_SPINS);
        self.receiver.recv()
    }

    /// A message if one is waiting, without spinning or sleeping.
    pub(super) fn try_recv(&self) -> Option<T> {
        self.receiver.try_recv().ok()
    }

    pub(super) fn try_iter(&self) -> std::sync::mpsc::TryIter<'_, T> {
        self.receiver.try_iter()
    }
}
