//! The calls a sequence is made of, and how proptest draws them. Everything that names an
//! instance's object (a variable, a state, a buffer) is an index taken modulo what exists when
//! the call runs, so every shrunk sequence still means something.

use proptest::collection::vec;
use proptest::prelude::*;

/// One case: which packaged FMU, and the calls made to it (an instance is made first).
#[derive(Debug, Clone)]
pub struct Case {
    pub fmu: usize,
    pub ops: Vec<Op>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Debug, Clone, Copy)]
pub enum VrPick {
    /// The k-th declared variable of the type (modulo their number).
    Declared(u16),
    /// A value reference no variable of the type has.
    Unknown(u32),
}

/// A value to set, turned into the variable's type when the call is made.
#[derive(Debug, Clone, Copy)]
pub enum Val {
    /// The start value moved by this relative amount (an ordinary importer).
    Near(f64),
    /// These bits exactly (extreme, subnormal, non-finite).
    Bits(f64),
    Int(i32),
}

#[derive(Debug, Clone, Copy)]
pub enum Instantiation {
    Valid {
        logging_on: bool,
        odd_resources: bool,
    },
    WrongGuid,
    ModelExchange,
    BadType(i32),
    NullName,
    EmptyName,
    NullGuid,
    NullCallbacks,
}

#[derive(Debug, Clone, Copy)]
pub enum Category {
    Declared(u8),
    Unknown,
    Null,
}

#[derive(Debug, Clone, Copy)]
pub enum TimePick {
    /// Where the last step ended.
    Expected,
    /// That, times (1 + x) with |x| tiny: an importer's round-off.
    Nudged(f64),
    /// That plus x.
    Offset(f64),
    /// x itself.
    Raw(f64),
}

/// The `*FMUstate` given to GetFMUstate / DeSerializeFMUstate.
#[derive(Debug, Clone, Copy)]
pub enum Slot {
    New,
    Existing(u8),
    Foreign,
}

/// The `FMUstate` given to Set/Free/Serialize.
#[derive(Debug, Clone, Copy)]
pub enum Handle {
    /// The k-th state this instance handed out (live or already freed).
    Made(u8),
    Null,
    Foreign,
}

#[derive(Debug, Clone, Copy)]
pub enum SizePick {
    Right,
    Off(i8),
    NullBuffer,
    NullSize,
}

/// What is done to a serialized buffer before it is given back.
#[derive(Debug, Clone, Copy)]
pub enum Edit {
    Intact,
    FlipBit(u32),
    Truncate(u32),
    Extend,
    Garbage(u8),
    OtherFmu,
    /// Edited, then the CRC recomputed: only the FMU's validation stands in the way.
    Resealed(Resealed),
}

#[derive(Debug, Clone, Copy)]
pub enum Resealed {
    /// The k-th double field of the model part found in the buffer, overwritten.
    Double {
        at: u16,
        value: f64,
    },
    /// Any payload byte.
    Byte {
        at: u32,
        value: u8,
    },
    LayerPhase(u8),
    LayerTime(f64),
    LayerStart(f64),
}

#[derive(Debug, Clone)]
pub enum Op {
    Instantiate(Instantiation),
    FreeInstance,
    /// SetupExperiment(start), Enter, Exit: each call checked on its own.
    Init {
        start: f64,
    },
    /// Up to n steps of h from where the last one ended, each checked on its own.
    Run {
        steps: u8,
        h: f64,
    },
    SetDebugLogging {
        on: bool,
        categories: Vec<Category>,
        null_array: bool,
    },
    Setup {
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    Get {
        ty: Ty,
        vrs: Vec<VrPick>,
        null_arrays: bool,
    },
    Set {
        ty: Ty,
        values: Vec<(VrPick, Val)>,
        null_arrays: bool,
    },
    DoStep {
        t: TimePick,
        h: f64,
        no_set_prior: bool,
    },
    CancelStep,
    StatusQuery {
        which: u8,
        kind: i32,
        null_value: bool,
    },
    Unsupported {
        which: u8,
    },
    GetState(Slot),
    SetState(Handle),
    FreeState {
        handle: Handle,
        null_pointer: bool,
    },
    Serialize {
        handle: Handle,
        size: SizePick,
    },
    Deserialize {
        buffer: u8,
        edit: Edit,
        slot: Slot,
    },
    /// A call with a NULL fmi2Component.
    NullComponent {
        which: u8,
    },
}

fn interesting_f64() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        1e-3,
        1e6,
        -1e6,
        1e17,
        1e300,
        -1e300,
        1e308,
        -1e308,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        1e-300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ])
}

/// Any f64 at all, NaN and infinities included.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![interesting_f64(), any::<f64>()]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => prop::sample::select(vec![1e-3, 2e-3, 1e-2, 0.05]),
        3 => 1e-4..0.1f64,
        2 => prop::sample::select(vec![
            0.0, -1e-3, 1e-12, 5e-324, 1.0, 10.0, 1e3, 1e6, 1e300,
            f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
        ]),
        1 => any_f64(),
    ]
}

fn start_time() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(0.0),
        2 => -10.0..10.0f64,
        1 => prop::sample::select(vec![1e6, 1e15, 1e17, -1e17, 1e300]),
        1 => any_f64(),
    ]
}

fn vr_pick() -> impl Strategy<Value = VrPick> {
    prop_oneof![
        9 => any::<u16>().prop_map(VrPick::Declared),
        1 => prop_oneof![Just(u32::MAX), 150..100_000u32, any::<u32>()].prop_map(VrPick::Unknown),
    ]
}

fn ty() -> impl Strategy<Value = Ty> {
    prop_oneof![
        8 => Just(Ty::Real),
        2 => Just(Ty::Integer),
        2 => Just(Ty::Boolean),
        1 => Just(Ty::String),
    ]
}

fn val() -> impl Strategy<Value = Val> {
    prop_oneof![
        6 => (-0.5..0.5f64).prop_map(Val::Near),
        1 => (-20.0..20.0f64).prop_map(Val::Near),
        3 => any_f64().prop_map(Val::Bits),
        1 => prop_oneof![-3..12i32, any::<i32>()].prop_map(Val::Int),
    ]
}

fn instantiation() -> impl Strategy<Value = Instantiation> {
    prop_oneof![
        4 => (any::<bool>(), any::<bool>())
            .prop_map(|(logging_on, odd_resources)| Instantiation::Valid { logging_on, odd_resources }),
        1 => prop_oneof![
            Just(Instantiation::WrongGuid),
            Just(Instantiation::ModelExchange),
            any::<i32>().prop_map(Instantiation::BadType),
            Just(Instantiation::NullName),
            Just(Instantiation::EmptyName),
            Just(Instantiation::NullGuid),
            Just(Instantiation::NullCallbacks),
        ],
    ]
}

fn time_pick() -> impl Strategy<Value = TimePick> {
    prop_oneof![
        8 => Just(TimePick::Expected),
        1 => (-1e-12..1e-12f64).prop_map(TimePick::Nudged),
        1 => prop_oneof![-1.0..1.0f64, interesting_f64()].prop_map(TimePick::Offset),
        1 => any_f64().prop_map(TimePick::Raw),
    ]
}

fn slot() -> impl Strategy<Value = Slot> {
    prop_oneof![
        6 => Just(Slot::New),
        3 => any::<u8>().prop_map(Slot::Existing),
        1 => Just(Slot::Foreign),
    ]
}

fn handle() -> impl Strategy<Value = Handle> {
    prop_oneof![
        8 => any::<u8>().prop_map(Handle::Made),
        1 => Just(Handle::Null),
        1 => Just(Handle::Foreign),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    let resealed = prop_oneof![
        6 => (any::<u16>(), any_f64()).prop_map(|(at, value)| Resealed::Double { at, value }),
        3 => (any::<u32>(), any::<u8>()).prop_map(|(at, value)| Resealed::Byte { at, value }),
        1 => (0..8u8).prop_map(Resealed::LayerPhase),
        1 => any_f64().prop_map(Resealed::LayerTime),
        1 => any_f64().prop_map(Resealed::LayerStart),
    ];
    prop_oneof![
        4 => Just(Edit::Intact),
        1 => any::<u32>().prop_map(Edit::FlipBit),
        1 => any::<u32>().prop_map(Edit::Truncate),
        1 => Just(Edit::Extend),
        1 => any::<u8>().prop_map(Edit::Garbage),
        1 => Just(Edit::OtherFmu),
        6 => resealed.prop_map(Edit::Resealed),
    ]
}

fn size_pick() -> impl Strategy<Value = SizePick> {
    prop_oneof![
        8 => Just(SizePick::Right),
        1 => any::<i8>().prop_filter("off by something", |d| *d != 0).prop_map(SizePick::Off),
        1 => Just(SizePick::NullBuffer),
        1 => Just(SizePick::NullSize),
    ]
}

fn category() -> impl Strategy<Value = Category> {
    prop_oneof![
        8 => any::<u8>().prop_map(Category::Declared),
        1 => Just(Category::Unknown),
        1 => Just(Category::Null),
    ]
}

pub fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => instantiation().prop_map(Op::Instantiate),
        1 => Just(Op::FreeInstance),
        6 => start_time().prop_map(|start| Op::Init { start }),
        8 => (1..40u8, prop::sample::select(vec![1e-3, 2e-3, 1e-2]))
            .prop_map(|(steps, h)| Op::Run { steps, h }),
        1 => (any::<bool>(), vec(category(), 0..4), prop::bool::weighted(0.1))
            .prop_map(|(on, categories, null_array)| Op::SetDebugLogging { on, categories, null_array }),
        2 => (prop::option::of(any_f64()), start_time(), prop::option::weighted(0.3, any_f64()))
            .prop_map(|(tolerance, start, stop)| Op::Setup { tolerance, start, stop }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => (ty(), vec(vr_pick(), 0..8), prop::bool::weighted(0.05))
            .prop_map(|(ty, vrs, null_arrays)| Op::Get { ty, vrs, null_arrays }),
        10 => (ty(), vec((vr_pick(), val()), 0..6), prop::bool::weighted(0.05))
            .prop_map(|(ty, values, null_arrays)| Op::Set { ty, values, null_arrays }),
        6 => (time_pick(), step_size(), any::<bool>())
            .prop_map(|(t, h, no_set_prior)| Op::DoStep { t, h, no_set_prior }),
        1 => Just(Op::CancelStep),
        1 => (0..5u8, prop_oneof![0..3i32, any::<i32>()], any::<bool>())
            .prop_map(|(which, kind, null_value)| Op::StatusQuery { which, kind, null_value }),
        1 => (0..3u8).prop_map(|which| Op::Unsupported { which }),
        4 => slot().prop_map(Op::GetState),
        4 => handle().prop_map(Op::SetState),
        2 => (handle(), prop::bool::weighted(0.1))
            .prop_map(|(handle, null_pointer)| Op::FreeState { handle, null_pointer }),
        3 => (handle(), size_pick()).prop_map(|(handle, size)| Op::Serialize { handle, size }),
        5 => (any::<u8>(), edit(), slot())
            .prop_map(|(buffer, edit, slot)| Op::Deserialize { buffer, edit, slot }),
        1 => any::<u8>().prop_map(|which| Op::NullComponent { which }),
    ]
}

pub fn case(max_len: usize) -> impl Strategy<Value = Case> {
    (0..2usize, vec(op(), 1..max_len)).prop_map(|(fmu, ops)| Case { fmu, ops })
}
