#include "host/vulkan/vulkan_api.h"

#include <dlfcn.h>

#include <mutex>

namespace pg::vk {

#define PG_VULKAN_DEFINE_FUNCTION(name) PFN_##name name = nullptr;
PG_VULKAN_CORE_FUNCTIONS(PG_VULKAN_DEFINE_FUNCTION)
#undef PG_VULKAN_DEFINE_FUNCTION

namespace {

struct ResolvedFunctions {
#define PG_VULKAN_FUNCTION_MEMBER(name) PFN_##name name = nullptr;
    PG_VULKAN_CORE_FUNCTIONS(PG_VULKAN_FUNCTION_MEMBER)
#undef PG_VULKAN_FUNCTION_MEMBER
};

void setWhy(std::string* why, std::string message) {
    if (why) *why = std::move(message);
}

// Opens `fileName` and resolves every entry point into `out`. On failure the library is closed
// again (nothing of it was used) and *why says what is missing.
bool openLoader(const std::string& fileName, ResolvedFunctions& out, void** handleOut,
                std::string* why) {
    void* handle = dlopen(fileName.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* error = dlerror();
        setWhy(why, "the Vulkan loader " + fileName + " cannot be opened (" +
                        (error ? error : "unknown dlopen error") +
                        "); install the Debian package libvulkan1");
        return false;
    }
    const char* missing = nullptr;
#define PG_VULKAN_RESOLVE_FUNCTION(name)                                         \
    out.name = reinterpret_cast<PFN_##name>(dlsym(handle, #name));               \
    if (!out.name && !missing) missing = #name;
    PG_VULKAN_CORE_FUNCTIONS(PG_VULKAN_RESOLVE_FUNCTION)
#undef PG_VULKAN_RESOLVE_FUNCTION
    if (missing) {
        dlclose(handle);
        setWhy(why, fileName + " is not a usable Vulkan 1.2 loader: it does not export " +
                        missing + "; install the Debian package libvulkan1");
        return false;
    }
    *handleOut = handle;
    return true;
}

}  // namespace

const char* defaultVulkanLoaderName() { return "libvulkan.so.1"; }

bool checkVulkanLoaderLibrary(const std::string& fileName, std::string* why) {
    ResolvedFunctions functions;
    void* handle = nullptr;
    if (!openLoader(fileName, functions, &handle, why)) return false;
    // dlopen counts references: this closes only our reference, never a loaded loader in use.
    dlclose(handle);
    return true;
}

bool loadVulkanLoader(std::string* why) {
    static std::mutex mutex;
    static bool loaded = false;
    std::lock_guard<std::mutex> lock(mutex);
    if (loaded) return true;
    ResolvedFunctions functions;
    void* handle = nullptr;
    if (!openLoader(defaultVulkanLoaderName(), functions, &handle, why)) return false;
#define PG_VULKAN_INSTALL_FUNCTION(name) name = functions.name;
    PG_VULKAN_CORE_FUNCTIONS(PG_VULKAN_INSTALL_FUNCTION)
#undef PG_VULKAN_INSTALL_FUNCTION
    loaded = true;  // `handle` stays open until exit on purpose
    return true;
}

}  // namespace pg::vk
