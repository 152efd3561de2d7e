"""The registry every listed concept reads (algorithms, objectives, exports) and the
loading of plugin modules named in PYMOO_SGR_PLUGINS."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import pytest

from pymoo_sgr.core import registry as reg
from pymoo_sgr.core.registry import PluginError, Registry, RegistryError


@dataclass(frozen=True)
class Entry:
    name: str


def test_entries_keep_their_order_and_case_insensitive_lookup():
    r = Registry("thing")
    for n in ("GA", "PSO", "DE"):
        r.register(Entry(n))
    r.seal()
    assert r.names() == ("GA", "PSO", "DE")
    assert r["pso"].name == "PSO" and "de" in r and "CMAES" not in r
    with pytest.raises(RegistryError, match="unknown thing 'X'; use one of GA, PSO, DE"):
        r["X"]


def test_a_taken_name_a_missing_name_and_a_check_are_errors_where_registered():
    def check(e: Entry) -> None:
        if e.name.startswith("_"):
            raise RegistryError(f"thing {e.name!r}: a name may not start with '_'")

    r = Registry("thing", check=check)
    r.register(Entry("GA"))
    r.seal()
    with pytest.raises(RegistryError, match="'ga' is registered already"):
        r.register(Entry("ga"))
    with pytest.raises(RegistryError, match="non-empty string name"):
        r.register(Entry(""))
    with pytest.raises(RegistryError, match="may not start"):
        r.register(Entry("_x"))
    r.register(Entry("mine"))
    assert r.builtin_names() == ("GA",) and not r.is_builtin("mine")
    with pytest.raises(RegistryError, match="the package's own"):
        r.unregister("GA")
    r.unregister("mine")
    assert r.names() == ("GA",)


def test_plugins_from_the_environment_are_imported_once_on_first_read(tmp_path, monkeypatch):
    r = Registry("thing")
    r.seal()
    (tmp_path / "toy_plugin_a.py").write_text(
        "from tests_registry_target import R, Entry\nR.register(Entry('toy'))\n")
    target = type(sys)("tests_registry_target")
    target.R, target.Entry = r, Entry
    monkeypatch.setitem(sys.modules, "tests_registry_target", target)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv(reg.PLUGINS_ENV, " toy_plugin_a ,")
    monkeypatch.setattr(reg, "_LOADED", [])
    assert r.names() == ("toy",)
    assert r.names() == ("toy",)  # imported once: a second registration would raise
    assert reg.load_plugins() == ["toy_plugin_a"]


@pytest.mark.parametrize("body, message", [
    ("import no_such_module_anywhere\n", "cannot be imported: ModuleNotFoundError"),
    ("raise RuntimeError('boom')\n", "cannot be imported: RuntimeError: boom"),
])
def test_a_broken_plugin_is_one_error_naming_it_and_the_variable(tmp_path, monkeypatch,
                                                                  body, message):
    (tmp_path / "toy_plugin_bad.py").write_text(body)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv(reg.PLUGINS_ENV, "toy_plugin_bad")
    monkeypatch.setattr(reg, "_LOADED", [])
    monkeypatch.delitem(sys.modules, "toy_plugin_bad", raising=False)
    with pytest.raises(PluginError, match=rf"plugin 'toy_plugin_bad' \(named in the "
                       rf"environment variable PYMOO_SGR_PLUGINS\) {message}"):
        Registry("thing").names()


def test_an_installed_packages_entry_point_is_a_plugin_too(tmp_path, monkeypatch):
    import importlib.metadata as md

    r = Registry("thing")
    r.seal()
    (tmp_path / "toy_plugin_ep.py").write_text(
        "from tests_registry_target import R, Entry\nR.register(Entry('from-ep'))\n")
    target = type(sys)("tests_registry_target")
    target.R, target.Entry = r, Entry
    monkeypatch.setitem(sys.modules, "tests_registry_target", target)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delenv(reg.PLUGINS_ENV, raising=False)
    ep = md.EntryPoint(name="mine", value="toy_plugin_ep", group=reg.PLUGIN_GROUP)
    monkeypatch.setattr(md, "entry_points",
                        lambda group=None: [ep] if group == reg.PLUGIN_GROUP else [])
    monkeypatch.setattr(reg, "_LOADED", [])
    monkeypatch.setattr(reg, "_SCANNED", [])
    monkeypatch.setattr(reg, "_ENTRY_POINTS", [])
    assert reg.plugin_modules() == [
        ("toy_plugin_ep", f"the entry point 'mine' of group {reg.PLUGIN_GROUP}")]
    assert r.names() == ("from-ep",)
