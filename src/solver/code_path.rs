//! The instruction set the hot loops run on, chosen once at run time.
//!
//! The integrator's sample loop, the bearing model's right-hand side and
//! the kurtogram's filter bank are each compiled twice: for the target's
//! baseline and for AVX2. Which copy runs is a [`CodePath`], and the only
//! way to get an AVX2 one is [`CodePath::fastest`] or
//! [`CodePath::available`], which ask the CPU. So holding a
//! [`CodePath::Avx2`] is the proof that calling the AVX2 copy is sound,
//! and no safe function can select an instruction set the CPU lacks. Both
//! copies do the same IEEE operations in the same order (no fused
//! multiply-add), so they give the same bits.

/// A compiled copy of the hot loops that this CPU can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CodePath {
    /// The target's baseline instructions (SSE2 on x86-64): every CPU.
    Portable,
    /// AVX2, reported by this CPU.
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2),
}

/// Evidence that this CPU supports AVX2: a value exists only where the CPU
/// said so at run time (the field is private, and [`Avx2::detect`] is the
/// one constructor).
///
/// It holds `pulp`'s token for the x86-64-v3 level, whose vector
/// operations the roller loop is written in: AVX2 with FMA, BMI1, BMI2
/// and LZCNT, which the CPUs with AVX2 (Intel Haswell, AMD Excavator and
/// later) have with it. `pulp` builds one only after detecting every
/// feature of the level.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub struct Avx2 {
    simd: pulp::x86::V3,
}

/// Every value is the same evidence.
#[cfg(target_arch = "x86_64")]
impl PartialEq for Avx2 {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(target_arch = "x86_64")]
impl Eq for Avx2 {}

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// `Some` if this CPU supports AVX2.
    pub fn detect() -> Option<Self> {
        pulp::x86::V3::try_new().map(|simd| Self { simd })
    }

    /// The vector operations this evidence allows.
    #[inline(always)]
    pub(crate) fn simd(self) -> pulp::x86::V3 {
        self.simd
    }
}

impl CodePath {
    /// The fastest copy this CPU runs: the one dispatch decision of the
    /// crate's model and integrator.
    pub fn fastest() -> Self {
        #[cfg(target_arch = "x86_64")]
        if let Some(cpu) = Avx2::detect() {
            return Self::Avx2(cpu);
        }
        Self::Portable
    }

    /// Every copy this CPU runs, [`CodePath::Portable`] first: what the
    /// tests compare, the portable copy being the reference.
    pub fn available() -> Vec<Self> {
        let mut paths = vec![Self::Portable];
        #[cfg(target_arch = "x86_64")]
        paths.extend(Avx2::detect().map(Self::Avx2));
        paths
    }

    /// The instruction set's name, as a user reads it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Portable => "portable",
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(_) => "AVX2",
        }
    }
}
