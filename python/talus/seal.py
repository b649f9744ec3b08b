"""The seal of a Talus file, checked as study/store/seal.cpp checks it (docs/store.md, "Checksums").

Every HDF5 file Talus writes starts with a 512-byte user block whose first 16 bytes are the magic
b"TALUSXH1" and the xxh64 (seed 0, little-endian) of every byte after those 16, to the end of the file.
A file that starts with the HDF5 signature instead has no seal (written before the seal, or by another
program) and is read unchecked, as Talus reads it. The hash comes from python3-xxhash, or else from the
libxxhash that Talus itself links (ctypes); with neither, a sealed file is refused rather than read unchecked.
"""
import ctypes
import ctypes.util

from .errors import StoreError

MAGIC = b"TALUSXH1"
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
SEAL_BYTES = 16
_CHUNK = 1 << 20


def _xxh64_factory():
    """A callable returning a fresh xxh64 hasher (update(bytes), intdigest()), or None if none is found."""
    try:
        import xxhash

        return lambda: xxhash.xxh64(seed=0)
    except ImportError:
        pass
    name = ctypes.util.find_library("xxhash")
    for candidate in ([name] if name else []) + ["libxxhash.so.0"]:
        try:
            lib = ctypes.CDLL(candidate)
            break
        except OSError:
            lib = None
    if lib is None:
        return None
    lib.XXH64_createState.restype = ctypes.c_void_p
    lib.XXH64_reset.argtypes = [ctypes.c_void_p, ctypes.c_ulonglong]
    lib.XXH64_update.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t]
    lib.XXH64_digest.argtypes = [ctypes.c_void_p]
    lib.XXH64_digest.restype = ctypes.c_ulonglong
    lib.XXH64_freeState.argtypes = [ctypes.c_void_p]

    class _Hasher:
        def __init__(self):
            self._state = lib.XXH64_createState()
            lib.XXH64_reset(self._state, 0)

        def update(self, data):
            """Adds the bytes `data` to the hash."""
            lib.XXH64_update(self._state, data, len(data))

        def intdigest(self):
            """The xxh64 of the bytes so far, as an int."""
            return int(lib.XXH64_digest(self._state))

        def __del__(self):
            lib.XXH64_freeState(self._state)

    return _Hasher


_new_hasher = _xxh64_factory()


def check_seal(path):
    """Checks the seal of the Talus file at `path`: returns "sealed" or "unsealed" (a plain HDF5 file);
    raises StoreError, naming the file and what does not match, for a damaged, truncated or foreign file."""
    with open(path, "rb") as f:
        head = f.read(SEAL_BYTES)
        if head[:8] == HDF5_SIGNATURE:
            return "unsealed"
        if len(head) < SEAL_BYTES or head[:8] != MAGIC:
            what = f"truncated ({len(head)} bytes)" if len(head) < SEAL_BYTES else "neither a Talus file (no seal) nor HDF5"
            raise StoreError(f"{path}: not an HDF5 file ({what}); give a Talus store or run file")
        if _new_hasher is None:
            raise StoreError(f"{path}: cannot check its seal (docs/store.md, Checksums): install python3-xxhash "
                             "(tools/deps.sh), or libxxhash")
        h = _new_hasher()
        size = SEAL_BYTES
        while True:
            chunk = f.read(_CHUNK)
            if not chunk:
                break
            h.update(chunk)
            size += len(chunk)
    want, got = int.from_bytes(head[8:16], "little"), h.intdigest()
    if want != got:
        raise StoreError(f"{path}: damaged: checksum mismatch (the file's seal is xxh64 {want:016x}, its {size} bytes "
                         f"hash to {got:016x}); `talus collate` rebuilds a store from its run files, a run file's run "
                         "runs again with `talus run`")
    return "sealed"
