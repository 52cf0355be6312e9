"""Compile the C sources in ``fmu_src/`` and pack FMI 2.0 (default) or FMI 3.0 Co-Simulation FMUs.

Each FMU holds ``modelDescription.xml`` (written from the model's C variable
table by a small generator program, so names, value references and start
values have one source of truth), the platform binary and ``sources/`` with
every C file, its headers and ``buildDescription.xml``, so that any FMI tool
can rebuild the binary. The FMI headers are taken from the installed
fmpy package at build time and are *not* shipped in ``sources/``: the importer
supplies its own. Both versions link the same instance core (``fmu_src/fmi/instance.c``);
an FMI 2.0 FMU adds ``fmi2_layer.c``, an FMI 3.0 FMU (``fmi=3``) ``fmi3_layer.c``, each only the
translation of its standard's signatures and status codes.

In the repository the shared C sources live in the :data:`~gearfmu.fmi.sources.SHARED` folders (``common/``,
``fmi/``, ``integrators/``, ``physics/``) and each model in a folder of its own, ``fmu_src/models/<Model>/``
(:func:`~gearfmu.fmi.sources.model_dirs`: its C files and headers, ``buildDescription.xml``, ``about.md``
and ``cases.json``); models are found from those folders, and from the folders named by
``$GEARFMU_MODEL_PATH`` (:mod:`gearfmu.fmi.sources` knows where; this module compiles). In an FMU's
``sources/`` the files lie side by side, so that any tool compiles them with ``sources/`` as the only include
directory.

Built FMUs are cached by a hash of their sources and compiler settings:
:func:`fmu_path` builds on first use and rebuilds only when a source changed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import fmpy

from ..files import atomic_write
from ..version import __version__
from .cross_check import ls_ref_files
from .documentation import documentation_page
from .sources import CASE_KEYS as CASE_KEYS  # these four are used elsewhere, importable from here as before
from .sources import DEFAULT_MODEL, SHARED, BuildError, license_file, model_dir, model_dirs, source_dir
from .sources import MODEL_PATH as MODEL_PATH
from .sources import MODELS as MODELS
from .sources import model_cases as model_cases

__all__ = [
    "INTERFACES",
    "PLATFORMS",
    "RELEASE_DATE",
    "BuildResult",
    "build_fmu",
    "c_sources",
    "cache_dir",
    "compile_flags",
    "compiler",
    "fmi_headers",
    "fmu_path",
    "generation_date",
    "host_platform",
    "platform_compiler",
    "include_flags",
    "model_sources",
    "strobe_library",
]

_WARNING_FLAGS = ["-Wall", "-Wextra", "-Wpedantic"]



#: The interfaces an FMU can declare: Co-Simulation, Model Exchange, or both in one FMU (one variable list).
INTERFACES: tuple[str, ...] = ("cs", "me", "both")

#: The platforms an FMU can carry a binary for: FMI 2.0 folder name -> (FMI 3.0 folder name, library extension).
#: The host's binary is built by :func:`compiler`; ``win64`` by mingw-w64 (:func:`platform_compiler`) from any host.
PLATFORMS: dict[str, tuple[str, str]] = {
    "linux64": ("x86_64-linux", ".so"),
    "win64": ("x86_64-windows", ".dll"),
    "darwin64": ("x86_64-darwin", ".dylib"),
}

#: mingw-w64 settings of the win64 DLL: C99 printf from mingw's ANSI stdio (msvcrt's knows no %zu), libgcc and
#: any winpthread linked statically (the DLL imports only KERNEL32 and msvcrt), no link time stamp (repeatable).
_WIN64_FLAGS = ["-D__USE_MINGW_ANSI_STDIO=1"]
_WIN64_LINK = ["-static-libgcc", "-static", "-Wl,--no-insert-timestamp"]


@dataclass(frozen=True)
class BuildResult:
    """Outcome of :func:`build_fmu`.

    Attributes
    ----------
    path : Path
        The written ``.fmu`` archive.
    warnings : str
        Everything the compiler wrote to stderr (empty for a clean build).
    """

    path: Path
    warnings: str


def fmi_headers() -> Path:
    """Return the directory of the FMI 2.0 headers shipped with fmpy.

    Returns
    -------
    Path
        The directory.
    """
    path = Path(fmpy.__file__).resolve().parent / "c-code"
    if not (path / "fmi2Functions.h").is_file():
        raise BuildError(f"fmi2Functions.h not found in {path}")
    return path


def model_sources(model: str) -> list[str]:
    """Return the C files of ``model`` as listed in its ``buildDescription.xml``.

    Parameters
    ----------
    model : str
        One of :data:`MODELS`.

    Returns
    -------
    list of str
        The file names (each unique across the shared folders and the model's).

    Raises
    ------
    BuildError
        An unknown model, or a build description that lists no file.
    """
    bd = model_dir(model) / "buildDescription.xml"
    root = ET.parse(bd).getroot()
    files = [e.get("name", "") for e in root.iter("SourceFile")]
    if not files:
        raise BuildError(f"{bd} lists no SourceFile")
    return files


def _find(name: str, model: str) -> Path:
    """Return the path of ``model``'s C file ``name``: in a shared folder or the model's (names are unique)."""
    folders = [source_dir() / room for room in SHARED] + [model_dir(model)]
    found = [d / name for d in folders if (d / name).is_file()]
    if len(found) != 1:
        raise BuildError(f"{name}: {'not found' if not found else 'in several folders'} in "
                         f"{', '.join(str(d) for d in folders)}")
    return found[0]


def c_sources(model: str, fmi: int = 2) -> list[Path]:
    """Return the paths of the C files of ``model``'s FMI ``fmi`` binary (its layer, the core, the model).

    Parameters
    ----------
    model : str
        One of :data:`MODELS`.
    fmi : {2, 3}
        FMI version.

    Returns
    -------
    list of Path
        The C files, in compilation order.
    """
    return [_find(f, model) for f in _sources(model, fmi)]


def include_flags(model: str | None = None) -> list[str]:
    """Return the ``-I`` flags of the shared folders and a model's own.

    The FMI headers come separately (:func:`fmi_headers`).

    Parameters
    ----------
    model : str, optional
        The model whose folder is searched too (default: every model's folder).

    Returns
    -------
    list of str
        The flags.
    """
    src = source_dir()
    own = [model_dir(model)] if model is not None else list(model_dirs().values())
    return [f"-I{d}" for d in [*(src / room for room in SHARED), *own]]


def _headers(model: str) -> list[Path]:
    """Return the headers an FMU of ``model`` ships: the shared folders' and the model's own."""
    folders = [source_dir() / room for room in SHARED] + [model_dir(model)]
    return sorted((h for d in folders for h in d.glob("*.h")), key=lambda p: p.name)


def compile_flags() -> list[str]:
    """Return the compiler flags used for the FMU binaries.

    Returns
    -------
    list of str
        The flags.
    """
    return ["-std=c99", "-O3", "-fPIC", "-shared", "-fvisibility=hidden", *_WARNING_FLAGS]


def compiler() -> str:
    """Return the C compiler command (``$CC`` or ``cc``).

    Returns
    -------
    str
        The command.
    """
    return os.environ.get("CC", "cc")


def host_platform() -> str:
    """Return the FMI 2.0 platform name of this machine (``linux64`` here), whose binary :func:`compiler` builds.

    Returns
    -------
    str
        The platform name.
    """
    return fmpy.platform


def platform_compiler(platform: str) -> str:
    """Return the C compiler that builds ``platform``'s binary.

    The host's is :func:`compiler`; ``win64`` is cross-compiled by mingw-w64 (``$GEARFMU_MINGW_CC`` or
    ``x86_64-w64-mingw32-gcc``, Debian's ``gcc-mingw-w64-x86-64``).

    Parameters
    ----------
    platform : str
        One of :data:`PLATFORMS`.

    Returns
    -------
    str
        The compiler command.

    Raises
    ------
    BuildError
        A platform this machine cannot build for, or a missing cross compiler.
    """
    if platform == host_platform():
        return compiler()
    if platform == "win64":
        cc = os.environ.get("GEARFMU_MINGW_CC", "x86_64-w64-mingw32-gcc")
        if shutil.which(cc) is None:
            raise BuildError(f"win64: the cross compiler {cc!r} is not installed (Debian: apt-get install "
                             "gcc-mingw-w64-x86-64; or set GEARFMU_MINGW_CC)")
        return cc
    known = ", ".join(PLATFORMS)
    raise BuildError(f"cannot build platform {platform!r} on {host_platform()} (known: {known}; this machine "
                     f"builds {host_platform()} and win64)")


def _binary_flags(platform: str) -> tuple[list[str], list[str]]:
    """Return (compile flags, link flags) of ``platform``'s FMU binary."""
    if platform == "win64" and platform != host_platform():
        return ["-std=c99", "-O3", "-shared", *_WARNING_FLAGS, *_WIN64_FLAGS], _WIN64_LINK
    return compile_flags(), []


def _check_fmi(fmi: int) -> int:
    if fmi not in (2, 3):
        raise BuildError(f"fmi must be 2 or 3, not {fmi!r}")
    return fmi


def _sources(model: str, fmi: int) -> list[str]:
    """Return the C files of ``model`` for an FMI ``fmi`` binary: FMI 3.0 swaps the FMI 2.0 layer for its own."""
    files = model_sources(model)
    return [("fmi3_layer.c" if f == "fmi2_layer.c" else f) for f in files] if _check_fmi(fmi) == 3 else files


def _source_hash(model: str, fmi: int = 2) -> str:
    h = hashlib.sha256()
    src = source_dir()
    h.update(f"fmi{fmi}".encode())
    files = [*c_sources(model, fmi), *_headers(model)]
    files += [*sorted(f for f in model_dir(model).iterdir() if f.is_file()), src / "tools" / "gen_model_description.c"]
    for f in files:
        h.update(f.name.encode())
        h.update(f.read_bytes())
    h.update(" ".join([compiler(), *compile_flags(), fmpy.platform]).encode())

    h.update(__version__.encode())
    h.update(generation_date().encode())
    h.update(Path(__file__).with_name("documentation.py").read_bytes())
    h.update(license_file().read_bytes())
    h.update((fmi_headers() / "fmi2FunctionTypes.h").read_bytes())
    if fmi == 3:
        h.update((fmi_headers() / "fmi3FunctionTypes.h").read_bytes())
        here = Path(__file__).resolve().parent
        for module in (here / "cross_check.py", here / "model.py", here.parent / "reference.py"):  # FMI-LS-REF
            h.update(module.read_bytes())
    return h.hexdigest()


#: The release date of this version of gearfmu: every FMU it generates carries it as its generationDateAndTime, so
#: that the same sources give the same FMU, byte for byte (``SOURCE_DATE_EPOCH`` overrides it).
RELEASE_DATE = "2026-12-24T00:00:00Z"


def generation_date() -> str:
    """Return the generationDateAndTime of the FMUs built now (xs:dateTime in UTC).

    ``$SOURCE_DATE_EPOCH`` (seconds since 1970, the reproducible-builds convention) where set, otherwise
    :data:`RELEASE_DATE`: a build is reproducible either way.

    Returns
    -------
    str
        E.g. ``"2026-12-24T00:00:00Z"``.

    Raises
    ------
    ValueError
        ``SOURCE_DATE_EPOCH`` is not a whole number of seconds.
    """
    import datetime

    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if not epoch:
        return RELEASE_DATE
    try:
        when = datetime.datetime.fromtimestamp(int(epoch), tz=datetime.UTC)
    except ValueError:
        raise ValueError(f"SOURCE_DATE_EPOCH = {epoch!r} is invalid: seconds since 1970 expected") from None
    return when.strftime("%Y-%m-%dT%H:%M:%SZ")


def cache_dir() -> Path:
    """Return the FMU cache directory (``$GEARFMU_CACHE`` or ``~/.cache/gearfmu``).

    Returns
    -------
    Path
        The directory (not created here).
    """
    env = os.environ.get("GEARFMU_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "gearfmu"


def _run(cmd: list[str], cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    try:
        res = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False)
    except FileNotFoundError as exc:
        raise BuildError(f"cannot run {cmd[0]!r}: {exc}. Install a C compiler (gcc) or set CC.") from exc
    if res.returncode != 0:
        raise BuildError(f"command failed ({res.returncode}): {' '.join(cmd)}\n{res.stdout}{res.stderr}")
    return res


def _model_description(model: str, work: Path, fmi: int = 2, interface: str = "cs") -> tuple[str, str, str | None]:
    """Compile and run the generator; return (model description, compiler stderr, terminals).

    ``terminals``: FMI 3.0's ``terminalsAndIcons.xml``, or None (FMI 2.0, or a model without terminals).
    """
    src = source_dir()
    exe = work / "gen_model_description"
    cfiles = [_find(f, model) for f in model_sources(model) if f not in ("fmi2_layer.c", "instance.c")]
    cmd = [compiler(), "-std=c99", "-O0", *_WARNING_FLAGS, *include_flags(model), "-o", str(exe),
           str(src / "tools" / "gen_model_description.c"), *map(str, cfiles), "-lm"]
    res = _run(cmd)

    args = ["--fmi3"] if fmi == 3 else []
    args += [f"--kind={interface}", f"--tool=gearfmu {__version__}", f"--date={generation_date()}",
             *([] if fmi == 3 else model_sources(model))]
    xml = _run([str(exe), *args]).stdout
    terminals = _run([str(exe), "--terminals"]).stdout if fmi == 3 else None
    return xml, res.stderr, (terminals if terminals and "<Terminal " in terminals else None)


def _build_description3(model: str) -> str:
    """Return ``sources/buildDescription.xml`` of an FMI 3.0 source FMU (``fmi3_layer.c`` over the core)."""
    root = ET.Element("fmiBuildDescription", {"fmiVersion": "3.0"})
    conf = ET.SubElement(root, "BuildConfiguration", {
        "modelIdentifier": model,
        "description": f"{model} as FMI 3.0 from C99 sources: fmi3_layer.c over the instance core; "
                       "the FMI 3.0 headers come from the importing tool"})
    files = ET.SubElement(conf, "SourceFileSet", {"language": "C99"})
    for f in _sources(model, 3):
        ET.SubElement(files, "SourceFile", {"name": f})
    ET.SubElement(conf, "Library", {"name": "m"})
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def _compile_binary(model: str, fmi: int, platform: str, work: Path) -> tuple[Path, str, str]:
    """Compile ``model``'s FMI ``fmi`` binary for ``platform``; return (library, its path in the FMU, stderr)."""
    cflags, lflags = _binary_flags(platform)
    folder = PLATFORMS[platform][0] if fmi == 3 else platform
    libname = model + PLATFORMS[platform][1]
    lib = work / platform / libname
    lib.parent.mkdir()
    cmd = [platform_compiler(platform), *cflags, *include_flags(model), f"-I{fmi_headers()}", "-o", str(lib),
           *map(str, c_sources(model, fmi)), *lflags, "-lm"]
    res = _run(cmd)
    return lib, f"binaries/{folder}/{libname}", res.stderr


def _check_platforms(platforms: Sequence[str] | None) -> list[str]:
    chosen = list(dict.fromkeys(platforms)) if platforms else [host_platform()]
    for p in chosen:
        if p not in PLATFORMS:
            raise BuildError(f"unknown platform {p!r}; known: {', '.join(PLATFORMS)}")
        platform_compiler(p)  # refuse before compiling anything
    return chosen


def _check_interface(interface: str) -> str:
    if interface not in INTERFACES:
        raise BuildError(f"interface must be one of {', '.join(INTERFACES)}, not {interface!r}")
    return interface


def build_fmu(model: str = DEFAULT_MODEL, out_dir: str | os.PathLike[str] = ".", fmi: int = 2,
              platforms: Sequence[str] | None = None, interface: str = "cs") -> BuildResult:
    """Compile ``model`` and write ``<out_dir>/<model>.fmu``.

    Parameters
    ----------
    model : str
        One of :data:`MODELS`.
    out_dir : path-like
        Directory for the archive (created if missing).
    fmi : {2, 3}
        The FMI version of the archive (the same C core either way).
    platforms : sequence of str, optional
        The binaries the FMU carries, by FMI 2.0 platform name (:data:`PLATFORMS`; FMI 3.0 archives use the
        matching platform tuple): this machine's by default; ``("linux64", "win64")`` adds a DLL cross-compiled
        with mingw-w64 from the same sources.
    interface : {"cs", "me", "both"}
        The interfaces the FMU declares: Co-Simulation (default), Model Exchange, or both in one FMU. The binary
        is the same; a model without a Model Exchange interface refuses ``"me"`` and ``"both"``.

    Returns
    -------
    BuildResult
        Path of the archive and the compiler's diagnostics.

    Raises
    ------
    BuildError
        If the compiler is missing or a compilation fails.
    """
    out = Path(out_dir)
    sources = c_sources(model, fmi)
    chosen = _check_platforms(platforms)
    _check_interface(interface)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="gearfmu-build-") as tmp:
        work = Path(tmp)
        xml, warnings, terminals = _model_description(model, work, fmi, interface)
        binaries = []
        for platform in chosen:
            lib, arcname, warn = _compile_binary(model, fmi, platform, work)
            binaries.append((lib, arcname))
            warnings += warn

        extra: dict[str, str] = {}
        if fmi == 3:
            extra = ls_ref_files(model, fmu_path(model, fmi=2))

        def pack(tmp: Path) -> None:
            with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
                z.writestr("modelDescription.xml", xml)
                z.writestr("documentation/index.html", documentation_page(xml, __version__))
                if terminals is not None:
                    z.writestr("terminalsAndIcons/terminalsAndIcons.xml", terminals)
                z.write(license_file(), "documentation/licenses/LICENSE.txt")
                for lib, arcname in binaries:
                    z.write(lib, arcname)
                for f in sources:
                    z.write(f, f"sources/{f.name}")
                for h in _headers(model):
                    z.write(h, f"sources/{h.name}")
                if fmi == 3:
                    z.writestr("sources/buildDescription.xml", _build_description3(model))
                    for arcname, text in extra.items():  # FMI-LS-REF: the experiment and its reference
                        z.writestr(arcname, text)
                else:
                    z.write(model_dir(model) / "buildDescription.xml", "sources/buildDescription.xml")

        target = atomic_write(out / f"{model}.fmu", pack)
    return BuildResult(target, warnings.strip())


def fmu_path(model: str = DEFAULT_MODEL, fmi: int = 2, interface: str = "cs") -> Path:
    """Return the path of a ready-built FMU, building it on first use.

    The FMU is cached under :func:`cache_dir` by a hash of its sources, the
    compiler and its flags, so it is rebuilt only when one of them changed.
    Safe to call from several processes at once (the archive is written to a
    temporary name and renamed into place).

    Parameters
    ----------
    model : str
        One of :data:`MODELS`.
    fmi : {2, 3}
        FMI version.
    interface : {"cs", "me", "both"}
        The interfaces it declares (:func:`build_fmu`).

    Returns
    -------
    Path
        The ``.fmu`` archive.
    """
    digest = _source_hash(model, _check_fmi(fmi))[:16]
    suffix = "" if _check_interface(interface) == "cs" else f"-{interface}"
    folder = cache_dir() / ((f"{model}-{digest}" if fmi == 2 else f"{model}-fmi3-{digest}") + suffix)
    target = folder / f"{model}.fmu"
    if target.is_file():
        return target
    folder.mkdir(parents=True, exist_ok=True)
    result = build_fmu(model, folder, fmi, interface=interface)
    if result.warnings:
        print(result.warnings, file=sys.stderr)
    return result.path


def strobe_library() -> Path:
    """Return the master-side C recording loop (``fmu_src/tools/strobe.c``) as a shared library.

    Built on first use into :func:`cache_dir` (by a hash of its source and the compiler settings), like
    the FMUs. :class:`gearfmu.fmi.fmu.Sampler` calls the FMU's FMI functions from it.

    Returns
    -------
    Path
        The shared library.

    Raises
    ------
    BuildError
        No compiler, or the compilation failed.
    """
    src = source_dir() / "tools" / "strobe.c"
    h = hashlib.sha256(src.read_bytes())
    h.update(" ".join([compiler(), *compile_flags(), fmpy.platform]).encode())
    for header in ("fmi2FunctionTypes.h", "fmi3FunctionTypes.h"):
        h.update((fmi_headers() / header).read_bytes())
    folder = cache_dir() / f"strobe-{h.hexdigest()[:16]}"
    target = folder / f"gearfmu_strobe{fmpy.sharedLibraryExtension}"
    if target.is_file():
        return target
    folder.mkdir(parents=True, exist_ok=True)

    def compile_to(tmp: Path) -> None:
        _run([compiler(), *compile_flags(), f"-I{fmi_headers()}", "-o", str(tmp), str(src)])

    return atomic_write(target, compile_to)


