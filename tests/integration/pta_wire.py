"""The frames as protocol/pta.dbc defines them, read with Debian's python3-canmatrix: the tests' one view of the wire.

Ids by message name and values by signal name in the DBC's physical units (m, Pa, s), as a CAN tool shows them; a
test never retypes an id, a byte offset or a scale.
"""
import os

import canmatrix
import canmatrix.formats

DBC = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "protocol", "pta.dbc")
_db = canmatrix.formats.loadp_flat(DBC)


def _frame(message):
    frame = _db.frame_by_name(message)
    if frame is None:
        raise KeyError(f"{DBC} defines no message {message}")
    return frame


def frame_id(message):
    """The CAN id of a message of pta.dbc, by its name (Sensor, ValveCommand, ...)."""
    return _frame(message).arbitration_id.id


def decode(can_id, data):
    """{signal: physical value} of a frame's data bytes."""
    frame = _db.frame_by_id(canmatrix.ArbitrationId(can_id))
    if frame is None:
        raise KeyError(f"{DBC} defines no frame 0x{can_id:X}")
    return {name: float(signal.phys_value) for name, signal in frame.decode(bytearray(data)).items()}


def encode(message, **signals):
    """The data bytes of `message` with these physical values, each rounded to its nearest step, every other signal 0.
    (canmatrix's own phys2raw truncates toward zero; the codec rounds to nearest.)"""
    frame = _frame(message)
    unknown = set(signals) - {signal.name for signal in frame.signals}
    if unknown:
        raise KeyError(f"{message} has no signal {sorted(unknown)} in {DBC}")
    raw = {signal.name: round((signals.get(signal.name, 0) - float(signal.offset)) / float(signal.factor))
           for signal in frame.signals}
    return bytes(frame.encode(raw))
