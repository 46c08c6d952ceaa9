namespace jw::ui { int placeholderToBeReplaced() { return 0; } }
