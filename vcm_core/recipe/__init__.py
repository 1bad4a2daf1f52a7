"""YAML recipes: load with positions, validate everything up front, report precisely."""

from vcm_core.recipe.errors import Problem, RecipeError
from vcm_core.recipe.load import load_recipe
from vcm_core.recipe.model import LocationQuery, Output, Recipe, Step

__all__ = ["LocationQuery", "Output", "Problem", "Recipe", "RecipeError", "Step", "load_recipe"]
