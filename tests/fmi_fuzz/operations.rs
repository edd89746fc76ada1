//! The operations of the fuzzer: the fmi2 calls it generates and their
//! arguments (what each argument stands for is resolved against an instance
//! when the call is made, in `worker.rs`), and the proptest strategies that
//! draw them. A case is [`INSTANCES`] sequences, one per instance and thread.

use std::ffi::c_int;

use proptest::prelude::*;

use crate::INSTANCES;

// ---------------------------------------------------------------------------
// Arguments
// ---------------------------------------------------------------------------

/// A Real value relative to a variable's range.
#[derive(Debug, Clone, Copy)]
pub enum RealArg {
    Start,
    Min,
    Max,
    BelowMin,
    AboveMax,
    /// min + f (max - min), f in [0, 1].
    InRange(f64),
    Zero,
    NegZero,
    NegOne,
    Nan,
    Inf,
    NegInf,
    Tiny,
    Subnormal,
    Huge,
    NegHuge,
}

#[derive(Debug, Clone, Copy)]
pub enum IntArg {
    Start,
    Min,
    Max,
    BelowMin,
    AboveMax,
    Zero,
    NegOne,
    IMin,
    IMax,
    Any(i32),
}

/// A value reference.
#[derive(Debug, Clone, Copy)]
pub enum VrArg {
    /// 0: input_torque, 1: input_speed.
    Input(u8),
    /// sensor.angle / sensor.window.
    Tunable(u8),
    /// Any Real variable (parameters, inputs, outputs, calculated).
    AnyReal(usize),
    /// Any Integer variable (counts, indices, choice codes).
    AnyInt(usize),
    Output(usize),
    /// Past the table: len + k, or huge.
    Unknown(u32),
}

/// How the arrays are passed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Arr {
    Valid,
    NullVr,
    NullValues,
    BothNull,
    /// n = 0 with valid pointers.
    ZeroN,
    /// n = 0 with NULL pointers.
    ZeroNNull,
}

#[derive(Debug, Clone, Copy)]
pub enum TArg {
    Exact,
    /// now (1 + r), |r| < 1e-11: within the FMU's tolerance.
    Drift(f64),
    /// now + d.
    Off(f64),
    Nan,
    Inf,
    NegInf,
}

#[derive(Debug, Clone, Copy)]
pub enum HArg {
    /// 10^e.
    Pow(f64),
    Tiny(f64),
    Zero,
    NegZero,
    Neg(f64),
    Nan,
    Inf,
    Huge(f64),
}

#[derive(Debug, Clone, Copy)]
pub enum TolArg {
    None,
    Some(f64),
}

#[derive(Debug, Clone, Copy)]
pub enum StopArg {
    None,
    /// start + d.
    After(f64),
    Before,
    Nan,
    Inf,
}

/// A log-category list entry.
#[derive(Debug, Clone, Copy)]
pub enum Cat {
    Known(u8),
    Bogus,
    NullEntry,
}

#[derive(Debug, Clone)]
pub enum Cats {
    /// n = 0, NULL.
    None,
    /// n > 0 with a NULL array.
    NullArray(usize),
    List(Vec<Cat>),
}

/// Which FMU state a call refers to.
#[derive(Debug, Clone, Copy)]
pub enum Ref {
    Own(usize),
    Freed(usize),
    Foreign(usize),
    Null,
    Garbage,
}

#[derive(Debug, Clone, Copy)]
pub enum Slot {
    /// state argument itself NULL.
    NullOuter,
    /// *state == NULL.
    Fresh,
    /// *state == one of ours (overwritten in place).
    Own(usize),
    Foreign(usize),
    Garbage,
}

#[derive(Debug, Clone, Copy)]
pub enum Buf {
    Exact,
    Larger,
    Smaller,
    Null,
}

#[derive(Debug, Clone, Copy)]
pub enum Blob {
    Own(usize),
    Foreign(usize),
    Truncated(usize, f64),
    /// (blob, bit index fraction, over the header when true).
    BitFlip(usize, f64, bool),
    FutureVersion(usize),
    OtherGuid(usize),
    Empty,
    /// A genuine state of an instance whose last step was discarded (stepFailed).
    Failed,
    NullBytes(usize),
    Garbage(usize),
}

#[derive(Debug, Clone, Copy)]
pub enum BadInst {
    NullCallbacks,
    NullLogger,
    EmptyName,
    NullName,
    WrongType(i32),
    WrongGuid,
    NullGuid,
    /// fmuResourceLocation NULL, a folder without the resources file, not a
    /// file: URI, a malformed escape, resources of another build (another
    /// GUID), resources of the 4-planet FMU with the 3-planet GUID.
    Resources(u8),
}

/// The five status functions (fmi2GetStatus, fmi2Get{Real,Integer,Boolean,String}Status).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StatusFn {
    Status,
    Real,
    Integer,
    Boolean,
    String,
}

/// Calls that must return fmi2Error: the functions this FMU does not offer,
/// and input derivatives given for value reference 0 (`sun.teeth`, an
/// Integer parameter, not a Real input).
#[derive(Debug, Clone, Copy)]
pub enum Unsupported {
    CancelStep,
    DirectionalDerivative,
    InputDerivatives,
    OutputDerivatives,
}

#[derive(Debug, Clone)]
pub enum Op {
    Setup(TolArg, f64, StopArg),
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    DebugLogging(bool, Cats),
    GetReal(Arr, Vec<VrArg>),
    GetInteger(Arr, Vec<VrArg>),
    SetReal(Arr, Vec<(VrArg, RealArg)>),
    SetInteger(Arr, Vec<(VrArg, IntArg)>),
    /// Boolean/String get/set (0 get bool, 1 get string, 2 set bool, 3 set string), arrays, n.
    NoVars(u8, Arr, usize),
    DoStep(TArg, HArg),
    GetState(Slot),
    SetState(Ref),
    FreeState(Ref, bool),
    StateSize(Ref, bool),
    Serialize(Ref, Buf),
    Deserialize(Blob, bool),
    /// A status query: function, kind, NULL value pointer.
    Status(StatusFn, c_int, bool),
    Unsupported(Unsupported),
    NullInstance(u8),
    Platform,
    Reinstantiate(BadInst, bool, u8),
    /// Back to stepping: in StepComplete a small step; else, when `.0 % 8 != 0` and
    /// an FMU state in StepComplete exists, fmi2SetFMUstate to it; else fmi2Reset,
    /// setup, enter and exit initialisation (each a checked call).
    Recover(u8),
}

#[derive(Debug, Clone)]
pub struct Seq {
    pub bad_first: BadInst,
    pub logging_on: bool,
    /// Start with setup / enter / exit initialisation.
    pub prelude: bool,
    pub ops: Vec<Op>,
}

// ---------------------------------------------------------------------------
// Strategies
// ---------------------------------------------------------------------------

fn real_arg() -> impl Strategy<Value = RealArg> {
    prop_oneof![
        10 => Just(RealArg::Start),
        3 => Just(RealArg::Min),
        3 => Just(RealArg::Max),
        1 => Just(RealArg::BelowMin),
        1 => Just(RealArg::AboveMax),
        24 => (0.0..=1.0f64).prop_map(RealArg::InRange),
        1 => Just(RealArg::Zero),
        1 => Just(RealArg::NegZero),
        1 => Just(RealArg::NegOne),
        1 => Just(RealArg::Nan),
        1 => Just(RealArg::Inf),
        1 => Just(RealArg::NegInf),
        1 => Just(RealArg::Tiny),
        1 => Just(RealArg::Subnormal),
        1 => Just(RealArg::Huge),
        1 => Just(RealArg::NegHuge),
    ]
}

fn int_arg() -> impl Strategy<Value = IntArg> {
    prop_oneof![
        4 => Just(IntArg::Start),
        2 => Just(IntArg::Min),
        2 => Just(IntArg::Max),
        1 => Just(IntArg::BelowMin),
        1 => Just(IntArg::AboveMax),
        1 => Just(IntArg::Zero),
        1 => Just(IntArg::NegOne),
        1 => Just(IntArg::IMin),
        1 => Just(IntArg::IMax),
        1 => any::<i32>().prop_map(IntArg::Any),
    ]
}

fn vr_arg() -> impl Strategy<Value = VrArg> {
    prop_oneof![
        24 => (0u8..2).prop_map(VrArg::Input),
        2 => (0u8..2).prop_map(VrArg::Tunable),
        3 => any::<usize>().prop_map(VrArg::AnyReal),
        2 => any::<usize>().prop_map(VrArg::AnyInt),
        4 => any::<usize>().prop_map(VrArg::Output),
        1 => prop_oneof![Just(0u32), Just(1), Just(1000), Just(u32::MAX), Just(1 << 31)]
            .prop_map(VrArg::Unknown),
    ]
}

fn arr() -> impl Strategy<Value = Arr> {
    prop_oneof![
        60 => Just(Arr::Valid),
        1 => Just(Arr::NullVr),
        1 => Just(Arr::NullValues),
        1 => Just(Arr::BothNull),
        1 => Just(Arr::ZeroN),
        1 => Just(Arr::ZeroNNull),
    ]
}

fn t_arg() -> impl Strategy<Value = TArg> {
    prop_oneof![
        80 => Just(TArg::Exact),
        3 => (-1e-11..1e-11f64).prop_map(TArg::Drift),
        1 => prop_oneof![Just(1e-3), Just(-1e-3), Just(1.0), Just(-1.0), Just(1e-6), Just(1e300)]
            .prop_map(TArg::Off),
        1 => Just(TArg::Nan),
        1 => Just(TArg::Inf),
        1 => Just(TArg::NegInf),
    ]
}

fn h_arg() -> impl Strategy<Value = HArg> {
    prop_oneof![
        90 => (-7.0..-3.3f64).prop_map(HArg::Pow),
        4 => (-3.3..-2.0f64).prop_map(HArg::Pow),
        1 => prop_oneof![Just(1e-300), Just(5e-324), Just(1e-17), Just(1e-15), Just(1e-13)]
            .prop_map(HArg::Tiny),
        1 => Just(HArg::Zero),
        1 => Just(HArg::NegZero),
        1 => prop_oneof![Just(-1e-3), Just(-1e300), Just(-5e-324)].prop_map(HArg::Neg),
        1 => Just(HArg::Nan),
        1 => Just(HArg::Inf),
        1 => prop_oneof![Just(10.0), Just(1e3), Just(1e300), Just(f64::MAX)].prop_map(HArg::Huge),
    ]
}

fn setup_op() -> impl Strategy<Value = Op> {
    let tol = prop_oneof![
        4 => Just(TolArg::None),
        4 => Just(TolArg::Some(1e-6)),
        1 => prop_oneof![Just(1e-4), Just(1e-2), Just(1e-10), Just(1e-12)].prop_map(TolArg::Some),
        1 => prop_oneof![Just(0.0), Just(-1e-6), Just(1e-13), Just(0.1), Just(f64::NAN), Just(f64::INFINITY)]
            .prop_map(TolArg::Some),
    ];
    let start = prop_oneof![
        8 => Just(0.0),
        2 => -1e3..1e3f64,
        1 => prop_oneof![Just(1e15), Just(-1e15), Just(1e300), Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(-0.0)],
    ];
    let stop = prop_oneof![
        6 => Just(StopArg::None),
        3 => prop_oneof![Just(1e-3), Just(1e-2), Just(0.05), Just(1.0), Just(0.0)].prop_map(StopArg::After),
        1 => Just(StopArg::Before),
        1 => Just(StopArg::Nan),
        1 => Just(StopArg::Inf),
    ];
    (tol, start, stop).prop_map(|(t, s, p)| Op::Setup(t, s, p))
}

fn cats() -> impl Strategy<Value = Cats> {
    let cat = prop_oneof![
        6 => (0u8..5).prop_map(Cat::Known),
        1 => Just(Cat::Bogus),
        1 => Just(Cat::NullEntry),
    ];
    prop_oneof![
        3 => Just(Cats::None),
        1 => (1usize..4).prop_map(Cats::NullArray),
        4 => prop::collection::vec(cat, 1..4).prop_map(Cats::List),
    ]
}

fn state_ref() -> impl Strategy<Value = Ref> {
    prop_oneof![
        8 => any::<usize>().prop_map(Ref::Own),
        2 => any::<usize>().prop_map(Ref::Freed),
        2 => any::<usize>().prop_map(Ref::Foreign),
        1 => Just(Ref::Null),
        1 => Just(Ref::Garbage),
    ]
}

fn slot() -> impl Strategy<Value = Slot> {
    prop_oneof![
        1 => Just(Slot::NullOuter),
        8 => Just(Slot::Fresh),
        3 => any::<usize>().prop_map(Slot::Own),
        1 => any::<usize>().prop_map(Slot::Foreign),
        1 => Just(Slot::Garbage),
    ]
}

fn blob() -> impl Strategy<Value = Blob> {
    prop_oneof![
        4 => any::<usize>().prop_map(Blob::Own),
        3 => any::<usize>().prop_map(Blob::Foreign),
        2 => (any::<usize>(), 0.0..1.0f64).prop_map(|(i, f)| Blob::Truncated(i, f)),
        3 => (any::<usize>(), 0.0..1.0f64, any::<bool>()).prop_map(|(i, f, h)| Blob::BitFlip(i, f, h)),
        1 => any::<usize>().prop_map(Blob::FutureVersion),
        1 => any::<usize>().prop_map(Blob::OtherGuid),
        1 => Just(Blob::Empty),
        2 => Just(Blob::Failed),
        1 => (1usize..100).prop_map(Blob::NullBytes),
        1 => (0usize..200).prop_map(Blob::Garbage),
    ]
}

fn bad_inst() -> impl Strategy<Value = BadInst> {
    prop_oneof![
        Just(BadInst::NullCallbacks),
        Just(BadInst::NullLogger),
        Just(BadInst::EmptyName),
        Just(BadInst::NullName),
        prop_oneof![Just(0), Just(2), Just(-1)].prop_map(BadInst::WrongType),
        Just(BadInst::WrongGuid),
        Just(BadInst::NullGuid),
        (0u8..6).prop_map(BadInst::Resources),
    ]
}

fn unsupported() -> impl Strategy<Value = Unsupported> {
    prop_oneof![
        Just(Unsupported::CancelStep),
        Just(Unsupported::DirectionalDerivative),
        Just(Unsupported::InputDerivatives),
        Just(Unsupported::OutputDerivatives),
    ]
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        1 => setup_op(),
        1 => Just(Op::EnterInit),
        1 => Just(Op::ExitInit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        1 => (any::<bool>(), cats()).prop_map(|(on, c)| Op::DebugLogging(on, c)),
        6 => (arr(), prop::collection::vec(vr_arg(), 1..4)).prop_map(|(a, v)| Op::GetReal(a, v)),
        2 => (arr(), prop::collection::vec(vr_arg(), 1..3)).prop_map(|(a, v)| Op::GetInteger(a, v)),
        7 => (arr(), prop::collection::vec((vr_arg(), real_arg()), 1..3)).prop_map(|(a, v)| Op::SetReal(a, v)),
        2 => (arr(), prop::collection::vec((vr_arg(), int_arg()), 1..3)).prop_map(|(a, v)| Op::SetInteger(a, v)),
        1 => (0u8..4, arr(), 0usize..3).prop_map(|(k, a, n)| Op::NoVars(k, a, n)),
        30 => (t_arg(), h_arg()).prop_map(|(t, h)| Op::DoStep(t, h)),
        30 => any::<u8>().prop_map(Op::Recover),
        5 => slot().prop_map(Op::GetState),
        2 => state_ref().prop_map(Op::SetState),
        2 => (state_ref(), prop::bool::weighted(0.1)).prop_map(|(r, n)| Op::FreeState(r, n)),
        1 => (state_ref(), prop::bool::weighted(0.2)).prop_map(|(r, n)| Op::StateSize(r, n)),
        2 => (state_ref(), prop_oneof![6 => Just(Buf::Exact), 1 => Just(Buf::Larger), 1 => Just(Buf::Smaller), 1 => Just(Buf::Null)])
            .prop_map(|(r, b)| Op::Serialize(r, b)),
        2 => (blob(), prop::bool::weighted(0.1)).prop_map(|(b, n)| Op::Deserialize(b, n)),
        2 => (prop_oneof![4 => Just(2), 1 => Just(0), 1 => Just(1), 1 => Just(3), 1 => Just(-1), 1 => Just(99)], prop::bool::weighted(0.1))
            .prop_map(|(k, n)| Op::Status(StatusFn::Real, k, n)),
        1 => (prop_oneof![4 => Just(3), 1 => Just(0), 1 => Just(2), 1 => Just(7)], prop::bool::weighted(0.1))
            .prop_map(|(k, n)| Op::Status(StatusFn::Boolean, k, n)),
        2 => (prop_oneof![Just(StatusFn::Status), Just(StatusFn::Integer), Just(StatusFn::String)],
              prop_oneof![3 => Just(0), 2 => Just(1), 1 => Just(2), 1 => Just(3), 1 => Just(-1), 1 => Just(5)], prop::bool::weighted(0.1))
            .prop_map(|(f, k, n)| Op::Status(f, k, n)),
        1 => unsupported().prop_map(Op::Unsupported),
        1 => (0u8..40).prop_map(Op::NullInstance),
        1 => Just(Op::Platform),
        1 => (bad_inst(), any::<bool>(), 0u8..4).prop_map(|(b, l, r)| Op::Reinstantiate(b, l, r)),
    ]
}

fn seq(calls: usize) -> impl Strategy<Value = Seq> {
    (
        bad_inst(),
        prop::bool::weighted(0.2),
        prop::bool::weighted(0.9),
        prop::collection::vec(op(), calls),
    )
        .prop_map(|(bad_first, logging_on, prelude, ops)| Seq {
            bad_first,
            logging_on,
            prelude,
            ops,
        })
}

pub fn case(calls: usize) -> impl Strategy<Value = Vec<Seq>> {
    prop::collection::vec(seq(calls), INSTANCES)
}
