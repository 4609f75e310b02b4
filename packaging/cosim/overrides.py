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
