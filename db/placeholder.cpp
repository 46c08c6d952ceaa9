namespace jw::db { int placeholderToBeReplaced() { return 0; } }
