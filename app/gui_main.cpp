// Placeholder until the workbench shell lands.
int main() { return 0; }
