"""The object catalog (``tasks/_objects.yaml``): what every category is, occupies and affords."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, model_validator

from minibehavior_abil.resources import tasks_dir
from minibehavior_abil.spec.errors import SpecError
from minibehavior_abil.spec.validation import validate_model
from minibehavior_abil.spec.vocabulary import Ability, Level, ObjectAction, Role
from minibehavior_abil.spec.yamlio import LineMap, load_yaml

MAX_CATEGORY_ID = 127
"""Largest category id: observation spaces use it as the bound, so adding a category never changes them."""


class _CategoryModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    id: int = Field(ge=1, le=MAX_CATEGORY_ID)
    furniture: bool = False
    footprint: tuple[int, int] = (1, 1)
    levels: tuple[Level, ...] = ()
    contain_levels: tuple[Level, ...] = ()
    walkable: bool = False
    color: str = "white"
    abilities: tuple[Ability, ...] = ()
    actions: tuple[ObjectAction, ...] = ()
    roles: tuple[Role, ...] = ()
    description: str = ""

    @model_validator(mode="after")
    def _consistent(self) -> _CategoryModel:
        if self.furniture:
            if not self.levels:
                raise ValueError("furniture must occupy at least one level (levels: [0] ...)")
            if not set(self.contain_levels) <= set(self.levels):
                raise ValueError("contain_levels must be a subset of levels")
            if min(self.footprint) < 1 or max(self.footprint) > 5:
                raise ValueError("footprint sides must be between 1 and 5 cells")
            if {"pickup", "drop", "drop_in"} & set(self.actions):
                raise ValueError("furniture cannot be picked up or dropped")
        else:
            if self.footprint != (1, 1) or self.levels or self.contain_levels or self.walkable:
                raise ValueError("items are 1x1 and have no levels, contain_levels or walkable")
        return self


Channel = Annotated[int, Field(ge=0, le=255)]
RGB = tuple[Channel, Channel, Channel]
"""A render colour: red, green and blue, 0-255."""


class _CatalogModel(BaseModel):
    model_config = ConfigDict(extra="forbid")

    colors: dict[str, RGB] = Field(default_factory=dict)
    categories: dict[str, _CategoryModel] = Field(min_length=1)


@dataclass(frozen=True)
class ObjectCategory:
    """One kind of object. Items are 1x1; furniture has a footprint and occupies ``levels``.

    ``index`` is the catalog's append-only ``id``: the category's number in observations.
    """

    name: str
    index: int
    furniture: bool
    footprint: tuple[int, int]
    levels: tuple[int, ...]
    contain_levels: tuple[int, ...]
    walkable: bool
    color: str
    abilities: tuple[str, ...]
    actions: tuple[str, ...]
    roles: tuple[str, ...]
    description: str = ""

    @property
    def pickable(self) -> bool:
        """Whether the agent can pick it up."""
        return "pickup" in self.actions

    @property
    def top_level(self) -> int:
        """Highest level the furniture occupies (items: -1)."""
        return max(self.levels) if self.levels else -1

    @property
    def bottom_level(self) -> int:
        """Lowest level the furniture occupies (items: 3)."""
        return min(self.levels) if self.levels else 3


@dataclass(frozen=True)
class Catalog:
    """Category name -> :class:`ObjectCategory` (file order); indices are the catalog's append-only ids.

    ``colors``: the render colour table, name -> ``(r, g, b)``; every category's ``color`` is one of its names.
    """

    path: str
    categories: dict[str, ObjectCategory]
    colors: Mapping[str, tuple[int, int, int]] = field(default_factory=lambda: MappingProxyType({}))

    def __getitem__(self, name: str) -> ObjectCategory:
        return self.categories[name]

    def __contains__(self, name: object) -> bool:
        return name in self.categories

    def names(self) -> list[str]:
        """Category names in file order."""
        return list(self.categories)

    def by_index(self, index: int) -> ObjectCategory:
        """The category with observation index (id) ``index``; ``KeyError`` when no category has it."""
        for category in self.categories.values():
            if category.index == index:
                return category
        raise KeyError(f"no category has id {index}")


def _check_ids_given(data: object, path: str | Path, lines: LineMap) -> None:
    """Every category has an ``id``; a missing one is reported with the next free id to give it."""
    entries = data.get("categories") if isinstance(data, dict) else None
    if not isinstance(entries, dict):
        return  # the schema reports it
    given = [e["id"] for e in entries.values() if isinstance(e, dict) and isinstance(e.get("id"), int)]
    for name, entry in entries.items():
        if isinstance(entry, dict) and "id" not in entry:
            free = max(given, default=0) + 1
            message = (
                f"category {name!r} has no id; ids are append-only, so give it the next free one: id: {free}"
            )
            raise SpecError(path, message, key=f"categories.{name}.id", line=lines.line(("categories", name)))


def parse_catalog(path: str | Path, text: str | None = None) -> Catalog:
    """Parse and validate a catalog file (or ``text`` standing for it)."""
    data, lines = load_yaml(path, text)
    _check_ids_given(data, path, lines)
    model = validate_model(_CatalogModel, data, path, lines)
    categories: dict[str, ObjectCategory] = {}
    owner: dict[int, str] = {}
    next_free = max(entry.id for entry in model.categories.values()) + 1
    for name, entry in model.categories.items():
        key, where = f"categories.{name}", lines.line(("categories", name))
        if not name.isidentifier() or name != name.lower():
            raise SpecError(path, "category names are lower_snake_case", key=key, line=where)
        if entry.id in owner:
            raise SpecError(
                path,
                f"id {entry.id} is already the id of {owner[entry.id]!r}; ids are unique and "
                f"append-only (next free id: {next_free})",
                key=key,
                line=where,
            )
        owner[entry.id] = name
        if entry.color not in model.colors:  # a new colour is data: one line in the colors: table
            message = (
                f"unknown colour {entry.color!r}: name one of the file's colors: table, "
                f"or add it there as {entry.color}: [r, g, b]"
            )
            line = lines.line(("categories", name, "color")) or where
            raise SpecError(path, message, key=f"{key}.color", line=line, choices=model.colors)
        fields = entry.model_dump(exclude={"id"})
        categories[name] = ObjectCategory(name=name, index=entry.id, **fields)
    colors = MappingProxyType(dict(model.colors))  # pydantic gives each RGB as a tuple
    return Catalog(str(path), categories, colors)


@lru_cache(maxsize=8)
def load_catalog(path: str | None = None) -> Catalog:
    """Load ``tasks/_objects.yaml`` (cached)."""
    return parse_catalog(Path(path) if path else tasks_dir() / "_objects.yaml")
