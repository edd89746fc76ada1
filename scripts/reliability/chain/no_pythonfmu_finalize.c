/*
 * The control experiment of the drivetrain chain's exit abort
 * (scripts/reliability/README.md): preloaded, this empty function takes the
 * place of pythonfmu's exported finalizePythonInterpreter, which the
 * library's destructor calls through its PLT. With it, nothing resets
 * pythonfmu's static shared_ptr<PyState> after the exit handlers destroyed
 * it, so the use-after-free at exit is gone and nothing else changes.
 * chain_repeat.sh builds and preloads it with SHIM=1.
 */
void finalizePythonInterpreter(void) {}
