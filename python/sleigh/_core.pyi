"""Type stubs for the compiled core (`sleigh._core`): JSON and CSV text in and out."""

from typing import Any, Callable, Optional

class SleighError(ValueError): ...
class IntegrationError(SleighError): ...

def presets() -> list[tuple[str, str]]: ...
def preset(name: str) -> str: ...
def default_preset(what: str) -> str: ...
def check(json: str) -> str: ...
def set_number(json: str, key: str, value: float) -> str: ...
def run(json: str, rtol: Optional[float] = None, atol: Optional[float] = None) -> str: ...
def sweep_len(
    json: str,
    vary: list[str],
    observe: Optional[str] = None,
    t_end: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> tuple[int, str]: ...
def sweep(
    json: str,
    vary: list[str],
    observe: Optional[str] = None,
    t_end: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    threads: Optional[int] = None,
    start: Optional[int] = None,
    end: Optional[int] = None,
    header: bool = True,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> str: ...
def section(
    json: str,
    surface: str = "r=0",
    direction: str = "up",
    count: int = 100,
    t_end: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
) -> str: ...
def shape(json: str) -> str: ...
def cycle(json: str, transient: Optional[float] = None, rtol: Optional[float] = None, atol: Optional[float] = None) -> str: ...
def steer(
    json: str,
    goals: Optional[list[tuple[float, float]]] = None,
    route: bool = False,
    random: int = 8,
    seed: int = 1,
    capture: float = 0.5,
    t_max: float = 600.0,
    r_min: Optional[float] = None,
    r_max: Optional[float] = None,
    rate: Optional[float] = None,
    max_work: Optional[float] = None,
    planner: str = "pump",
    progress: Optional[Callable[[int, int], Any]] = None,
) -> str: ...
def held_mass(json: str, t: float = 0.0, rtol: Optional[float] = None, atol: Optional[float] = None) -> str: ...
def table(csv: str) -> tuple[list[str], list[Any]]: ...
