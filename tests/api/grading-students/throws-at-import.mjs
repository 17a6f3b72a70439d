// A student module that throws while it is imported (the grader must report it, not crash).
export function getNonsingularSelection() {
  return [];
}
throw new Error('broken at import');
