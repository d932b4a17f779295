// STAND-IN, NOT PX4 CODE (see tests/support/px4/STANDIN.md).
#pragma once
#include <atomic>
#include <string.h>

static constexpr int task_id_is_work_queue = -2;

template <class T>
class ModuleBase {
public:
	virtual ~ModuleBase() = default;
	static int main(int argc, char *argv[]) {
		if (argc > 1 && strcmp(argv[1], "start") == 0) {
			return T::task_spawn(argc - 1, argv + 1);
		}
		return T::print_usage(nullptr);
	}
protected:
	bool should_exit() const { return _should_exit; }
	void exit_and_cleanup() { _object.store(nullptr); }
	static std::atomic<T *> _object;
	static int _task_id;
	bool _should_exit{false};
};
template <class T> std::atomic<T *> ModuleBase<T>::_object{nullptr};
template <class T> int ModuleBase<T>::_task_id{-1};

#define PRINT_MODULE_DESCRIPTION(text) ((void)(text))
#define PRINT_MODULE_USAGE_NAME(name, category) ((void)(name), (void)(category))
#define PRINT_MODULE_USAGE_COMMAND(name) ((void)(name))
#define PRINT_MODULE_USAGE_DEFAULT_COMMANDS() ((void)0)
