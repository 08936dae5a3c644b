//! The shipped macOS binaries, checked statically (this machine cannot run them;
//! xtask/src/macos.rs builds them): each is a 64-bit Mach-O dylib of the CPU its folder
//! names, loads nothing but libSystem, is known by its archive name (`@rpath/<model>.dylib`),
//! exports exactly the FMI functions the Linux build of the same model exports, takes no
//! elementary function from the system (the bits do not depend on where it runs, as
//! `elf.rs` checks on Linux), states the oldest macOS it loads on, and the ARM build is
//! signed (ad hoc), without which Apple silicon refuses to map it.

mod common;

use object::macho::{self, MachHeader64};
use object::read::macho::{LoadCommandVariant, MachHeader};
use object::{Endianness, NameOrOrdinal, Object, ObjectSymbol};
use std::collections::BTreeSet;

/// The folders of the Mac binaries and what each must hold: (folder, CPU type, oldest macOS
/// as (major, minor): Rust's deployment targets).
const MAC: [(&str, macho::CpuType, (u32, u32)); 3] = [
    ("darwin64", macho::CPU_TYPE_X86_64, (10, 12)),
    ("x86_64-darwin", macho::CPU_TYPE_X86_64, (10, 12)),
    ("aarch64-darwin", macho::CPU_TYPE_ARM64, (11, 0)),
];

const LIBSYSTEM: &str = "/usr/lib/libSystem.B.dylib";

/// What libSystem's libm exports that a model could call for its physics.
const MATH: [&str; 12] = [
    "_exp", "_log", "_pow", "_sin", "_cos", "_tan", "_atan", "_atan2", "_hypot", "_sqrt", "_expm1", "_log1p",
];

/// The names a binary exports, without the Mach-O leading underscore.
fn exports(bytes: &[u8]) -> BTreeSet<String> {
    let file = object::File::parse(bytes).expect("the binary parses");
    file.exports()
        .expect("the exports read")
        .map(|e| match e.expect("an export reads").name() {
            NameOrOrdinal::Name(name) => String::from_utf8_lossy(name).trim_start_matches('_').to_string(),
            NameOrOrdinal::Ordinal(k) => panic!("an export by ordinal ({k}) only"),
        })
        .collect()
}

/// A Mach-O dylib's load commands that matter here.
#[derive(Default)]
struct LoadCommands {
    install_name: Option<String>,
    dylibs: Vec<String>,
    /// The oldest macOS it loads on, as (major, minor).
    minimum_macos: Option<(u32, u32)>,
    signed: bool,
}

fn load_commands(bytes: &[u8]) -> (macho::CpuType, macho::FileType, LoadCommands) {
    let header = MachHeader64::<Endianness>::parse(bytes, 0).expect("a 64-bit Mach-O header");
    let endian = header.endian().expect("a known byte order");
    let mut found = LoadCommands::default();
    let mut commands = header.load_commands(endian, bytes, 0).expect("the load commands read");
    let version = |v: macho::Version| (u32::from(v.major()), u32::from(v.minor()));
    while let Some(command) = commands.next().expect("a load command reads") {
        let string = |offset| String::from_utf8_lossy(command.string(endian, offset).expect("a string")).into_owned();
        match command.variant().expect("a known load command") {
            LoadCommandVariant::IdDylib(d) => found.install_name = Some(string(d.dylib.name)),
            LoadCommandVariant::Dylib(d) => found.dylibs.push(string(d.dylib.name)),
            LoadCommandVariant::BuildVersion(b, _) => found.minimum_macos = Some(version(b.minos.get(endian))),
            LoadCommandVariant::VersionMin(v) if v.cmd.get(endian) == macho::LC_VERSION_MIN_MACOSX => {
                found.minimum_macos = Some(version(v.version.get(endian)));
            }
            LoadCommandVariant::LinkeditData(l) if l.cmd.get(endian) == macho::LC_CODE_SIGNATURE => found.signed = true,
            _ => {}
        }
    }
    (header.cputype(endian), header.filetype(endian), found)
}

#[test]
fn every_mac_binary_is_a_dylib_that_needs_only_libsystem() {
    let mut checked = 0;
    for archive in common::shipped_archives() {
        let archive_name = archive.path.display().to_string();
        let linux = archive
            .binaries
            .iter()
            .find(|(name, _)| name.starts_with("binaries/linux64/") || name.starts_with("binaries/x86_64-linux/"))
            .unwrap_or_else(|| panic!("{} has no x86-64 Linux binary to compare with", archive_name));
        let linux_exports = exports(&linux.1);
        assert!(
            ["fmi2DoStep", "fmi3DoStep"].iter().all(|f| linux_exports.contains(*f)),
            "{}: the Linux binary exports no FMI 2.0 and 3.0 functions ({} exports)",
            archive_name,
            linux_exports.len()
        );
        assert!(
            linux_exports
                .iter()
                .all(|e| e.starts_with("fmi2") || e.starts_with("fmi3")),
            "{}: the Linux binary exports more than FMI functions",
            archive_name
        );
        let macs: Vec<_> = archive
            .binaries
            .iter()
            .filter(|(name, _)| name.ends_with(".dylib"))
            .collect();
        let expected = if archive_name.contains("fmi3") { 2 } else { 1 };
        assert_eq!(macs.len(), expected, "{}: {} Mac binaries", archive_name, macs.len());
        for (name, bytes) in macs {
            let folder = name.split('/').nth(1).expect("binaries/<platform>/<file>");
            let &(_, cpu, oldest) = MAC
                .iter()
                .find(|(f, _, _)| *f == folder)
                .unwrap_or_else(|| panic!("{}: {name} is in no Mac platform folder", archive_name));
            let where_ = format!("{}:{name}", archive_name);
            let (cputype, filetype, commands) = load_commands(bytes);
            assert_eq!(filetype, macho::MH_DYLIB, "{where_} is not a dylib");
            assert_eq!(cputype, cpu, "{where_} is for another CPU");
            assert_eq!(commands.dylibs, [LIBSYSTEM], "{where_} loads more than libSystem");
            let file = name.rsplit('/').next().expect("a file name");
            assert_eq!(
                commands.install_name.as_deref(),
                Some(format!("@rpath/{file}").as_str()),
                "{where_}"
            );
            assert_eq!(commands.minimum_macos, Some(oldest), "{where_}: its oldest macOS");
            if cpu == macho::CPU_TYPE_ARM64 {
                assert!(commands.signed, "{where_} carries no code signature");
            }
            assert_eq!(
                exports(bytes),
                linux_exports,
                "{where_} exports other functions than Linux's"
            );
            let object = object::File::parse(&bytes[..]).expect("the binary parses");
            let math: Vec<String> = object
                .symbols()
                .filter(|s| s.is_undefined())
                .filter_map(|s| s.name().ok().map(str::to_string))
                .filter(|s| MATH.contains(&s.as_str()))
                .collect();
            assert!(math.is_empty(), "{where_} calls the system's {math:?}");
            checked += 1;
        }
    }
    assert_eq!(checked, 9, "three models, darwin64 in FMI 2.0, two Macs in FMI 3.0");
}
