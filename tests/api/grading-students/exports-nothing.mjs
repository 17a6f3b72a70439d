// A student module that exports none of the three functions (misspelt).
export function getNonSingularSelection() {
  return [];
}
