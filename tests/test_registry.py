"""The one registry type: lazy loading, duplicates named by both sources, broken plugins
named by plugin and package."""

from __future__ import annotations

from importlib.metadata import EntryPoint

import pytest

from acfbt.core import registry as core_registry
from acfbt.core.registry import Registry, RegistryError


class Thing:
    pass


def _plugins(monkeypatch, *points: EntryPoint) -> None:
    monkeypatch.setattr(core_registry, "declared", lambda group: list(points))


def test_duplicates_and_lookups():
    reg = Registry(
        "thing", "acfbt.things", check=lambda o: None if isinstance(o, type) else "is not a class"
    )
    reg.decorator("a", source="pkg-a")(Thing)
    reg.decorator("a", source="pkg-a")(Thing)  # the same object again: fine

    class Other:
        pass

    with pytest.raises(
        RegistryError,
        match=r"thing name 'a' is registered twice: by pkg-a .*Thing\) and by pkg-b .*Other\)",
    ):
        reg.decorator("a", source="pkg-b")(Other)
    with pytest.raises(RegistryError, match=r"@register_thing\('b'\) is not a class"):
        reg.decorator("b")(42)
    assert list(reg.all()) == ["a"] and reg.get("a").obj is Thing
    with pytest.raises(KeyError, match="unknown thing 'z'; known things: a"):
        reg.get("z")


def test_plugins_load_lazily_and_broken_ones_say_which(monkeypatch):
    reg = Registry(
        "thing", "acfbt.things", check=lambda o: None if isinstance(o, type) else "is not a class"
    )
    _plugins(monkeypatch, EntryPoint("good", f"{__name__}:Thing", "acfbt.things"))
    assert reg.plugin_names() == {"good"} and not reg.entries  # listed, not imported
    assert reg.get("good").obj is Thing and reg.get("good").source == f"{__name__}:Thing"
    reg = Registry("thing", "acfbt.things")
    reg.decorator("fine")(Thing)
    _plugins(monkeypatch, EntryPoint("gone", "no_such_package.mod:X", "acfbt.things"))
    # a broken plugin fails only what needs it: the rest loads and is listed
    assert list(reg.all()) == ["fine"]
    assert "gone" in reg.broken
    with pytest.raises(
        RegistryError, match="plugin thing 'gone' from no_such_package.mod:X failed to load"
    ):
        reg.get("gone")
    reg = Registry(
        "thing", "acfbt.things", check=lambda o: None if isinstance(o, type) else "is not a class"
    )
    _plugins(monkeypatch, EntryPoint("odd", "os:sep", "acfbt.things"))
    with pytest.raises(RegistryError, match="plugin thing 'odd' from os:sep is not a class"):
        reg.get("odd")


def test_isolation_keeps_registrations_inside():
    reg = Registry("thing", "acfbt.things")
    reg.decorator("outer")(Thing)
    with reg.isolated() as inner:
        reg.decorator("inner")(Thing)
        assert set(inner) == {"inner"}
    assert set(reg.entries) == {"outer"}


def test_skills_and_estimators_are_such_registries():
    from acfbt.perception import estimators
    from acfbt.skills import registry as skills

    assert isinstance(skills.REGISTRY, Registry) and isinstance(estimators.REGISTRY, Registry)
    assert issubclass(skills.SkillRegistryError, RegistryError)
    assert skills.get_skill("grasp").cls.skill_name == "grasp"
