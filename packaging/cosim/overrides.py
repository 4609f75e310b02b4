"""Parameter overrides, `component.variable=value`, as every master's `--set` takes them.

The grammar and the messages are the native master's too (crates/cosim-native, `Override`);
tests/data/override_cases.json holds the cases both must answer alike.
"""

from . import UserError


def parse(text):
    """"plant.Jx=0.05" -> ("plant", "Jx", "0.05")."""
    key, eq, value = text.partition("=")
    component, dot, variable = key.partition(".")
    if not eq or not dot or not component or not variable:
        raise UserError(f"override '{text}' is not of the form component.variable=value")
    return component, variable, value


def group(overrides, components):
    """["plant.Jx=0.05", ...] -> {"plant": {"Jx": "0.05"}, ...} for the given component names."""
    out = {name: {} for name in components}
    for text in overrides or []:
        component, variable, value = parse(text)
        if component not in out:
            raise UserError(
                f"override '{text}': no component '{component}' (the system has {', '.join(out)})"
            )
        out[component][variable] = value
    return out


_BOOLEANS = {"true": True, "1": True, "false": False, "0": False}  # case-insensitive, as the native master


def value(type_name, text, what):
    """The value of `text` as an FMI `type_name` (Real, Integer, Boolean), read as the native
    master reads it (Rust's f64 and i32 parsers): an Integer is decimal digits with an optional
    sign and must fit 32 bits; nothing wraps. `what` ("plant.Jx") names it in the error."""
    bad = UserError(f"'{what}': '{text}' is not a valid {type_name} value")
    text = str(text)
    if type_name == "Integer":
        digits = text[1:] if text[:1] in "+-" else text
        if not (digits.isascii() and digits.isdigit()):
            raise bad
        number = int(text)
        if not -(2**31) <= number < 2**31:
            raise bad
        return number
    if type_name == "Real":
        if not text.isascii() or text != text.strip() or "_" in text:
            raise bad
        try:
            return float(text)
        except ValueError:
            raise bad
    if type_name == "Boolean":
        flag = _BOOLEANS.get(text.lower())
        if flag is None:
            raise bad
        return flag
    raise UserError(f"'{what}' is of type {type_name}, which the tools do not set")


def fed(key, system):
    """"plant.wind_x" -> why an override of it would be ignored (a connection sets it every
    step), or None."""
    component, _, variable = key.partition(".")
    c = system.connection_into(component, variable)
    if c is None:
        return None
    return (f"{key} is an input fed by the connection {c.start_element}.{c.start_connector} -> "
            f"{c.end_element}.{c.end_connector}, which sets it every step")


def connected(text, system):
    """Refuses an override of an input that a connection sets every step (it would be ignored)."""
    component, variable, _ = parse(text)
    why = fed(f"{component}.{variable}", system)
    if why:
        raise UserError(f"override '{text}': {why}")
