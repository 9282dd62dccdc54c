// Linked into the OBJ and PLY fuzzers (fuzz/CMakeLists.txt), which it makes several times
// faster; see docs/fuzzing.md, "Where the mesh targets' time went".
//
// assimp's OBJ importer allocates and fills a 16 MiB buffer for every file, whatever its size
// (IOStreamBuffer's constructor), and its PLY importer allocates buffers as large as 1 MiB.
// Under AddressSanitizer every allocation above 128 KiB is a fresh mmap that is unmapped again
// when freed, so each input faults its buffers in page by page, and page faults in a virtual
// machine are slow (about 0.5 s for 16 MiB on the 2-core VM of docs/fuzzing.md, against 3 ms
// to fill memory already mapped). glibc's malloc would reuse the memory; ASan cannot be told
// to.
//
// So the mesh fuzzers replace the global operator new and delete: a block of 64 KiB or more
// is kept when it is deleted (up to 32 blocks, 64 MiB) and handed out again for the next
// request of between half its size and its size.
// Everything is still allocated by ASan's malloc and freed by its free, and a kept block is
// poisoned while it waits, so a use after delete is still reported (as use-after-poison). What
// is lost: ASan's new/delete mismatch reports (new vs free, new[] vs delete) in these two
// targets, and an overflow past a reused block within its old size is use-after-poison. The ASan
// runtime defines these operators too; the fuzzers link with
// --allow-multiple-definition so that these, linked first, are the ones used.

#include <sanitizer/allocator_interface.h>
#include <sanitizer/asan_interface.h>

#include <cstddef>
#include <cstdlib>
#include <mutex>
#include <new>

namespace {

// ASan serves requests above 128 KiB (with its redzones) by mmap; from 64 KiB up is kept.
constexpr size_t kLargeBlock = size_t{64} << 10;
constexpr int kKeptBlocks = 32;
constexpr size_t kMaxKeptBytes = size_t{64} << 20;

struct KeptBlock {
  void* pointer = nullptr;
  size_t capacity = 0;  // the size it was allocated with
};

// Constant-initialised, so usable by allocations made before main().
constinit std::mutex g_mutex;
constinit KeptBlock g_kept[kKeptBlocks];
constinit size_t g_kept_bytes = 0;
constinit int g_next = 0;  // the slot replaced next when all are taken

// A kept block of `size` to 2 * `size` bytes; the part past `size` stays poisoned, so an
// overflow into it is still reported.
void* TakeKept(size_t size) {
  const std::lock_guard lock(g_mutex);
  for (KeptBlock& block : g_kept) {
    if (block.pointer != nullptr && block.capacity >= size && block.capacity / 2 <= size) {
      void* pointer = block.pointer;
      block.pointer = nullptr;
      g_kept_bytes -= block.capacity;
      ASAN_UNPOISON_MEMORY_REGION(pointer, size);
      return pointer;
    }
  }
  return nullptr;
}

void* Allocate(size_t size) {
  if (size >= kLargeBlock) {
    if (void* pointer = TakeKept(size)) return pointer;
  }
  return std::malloc(size == 0 ? 1 : size);
}

// Keeps the block (poisoned) unless it is small; returns the block to free instead, if any.
void* Keep(void* pointer, size_t capacity) {
  const std::lock_guard lock(g_mutex);
  KeptBlock* slot = nullptr;
  for (KeptBlock& block : g_kept) {
    if (block.pointer == pointer) {  // deleted twice: freeing it twice lets ASan report it
      block.pointer = nullptr;
      g_kept_bytes -= block.capacity;
      ASAN_UNPOISON_MEMORY_REGION(pointer, capacity);
      std::free(pointer);
      return pointer;
    }
    if (block.pointer == nullptr) slot = &block;
  }
  void* replaced = nullptr;
  if (slot == nullptr || g_kept_bytes + capacity > kMaxKeptBytes) {
    slot = &g_kept[g_next];
    g_next = (g_next + 1) % kKeptBlocks;
    replaced = slot->pointer;
    if (replaced != nullptr) {
      g_kept_bytes -= slot->capacity;
      ASAN_UNPOISON_MEMORY_REGION(replaced, slot->capacity);
    }
  }
  if (g_kept_bytes + capacity > kMaxKeptBytes) {
    slot->pointer = nullptr;
    std::free(replaced);
    return pointer;  // too large to keep
  }
  ASAN_POISON_MEMORY_REGION(pointer, capacity);
  *slot = {pointer, capacity};
  g_kept_bytes += capacity;
  return replaced;
}

void Release(void* pointer) {
  if (pointer == nullptr) return;
  const size_t capacity = __sanitizer_get_allocated_size(pointer);
  std::free(capacity >= kLargeBlock ? Keep(pointer, capacity) : pointer);
}

void* AllocateOrThrow(size_t size) {
  void* pointer = Allocate(size);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}

// Over-aligned requests are rare and never kept.
void* AllocateAligned(size_t size, std::align_val_t alignment) noexcept {
  void* pointer = nullptr;
  const size_t align = static_cast<size_t>(alignment);
  if (posix_memalign(&pointer, align < sizeof(void*) ? sizeof(void*) : align,
                     size == 0 ? 1 : size) != 0)
    return nullptr;
  return pointer;
}

void* AllocateAlignedOrThrow(size_t size, std::align_val_t alignment) {
  void* pointer = AllocateAligned(size, alignment);
  if (pointer == nullptr) throw std::bad_alloc();
  return pointer;
}

}  // namespace

void* operator new(size_t size) { return AllocateOrThrow(size); }
void* operator new[](size_t size) { return AllocateOrThrow(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void* operator new[](size_t size, const std::nothrow_t&) noexcept { return Allocate(size); }
void operator delete(void* pointer) noexcept { Release(pointer); }
void operator delete[](void* pointer) noexcept { Release(pointer); }
void operator delete(void* pointer, size_t) noexcept { Release(pointer); }
void operator delete[](void* pointer, size_t) noexcept { Release(pointer); }
void operator delete(void* pointer, const std::nothrow_t&) noexcept { Release(pointer); }
void operator delete[](void* pointer, const std::nothrow_t&) noexcept { Release(pointer); }

void* operator new(size_t size, std::align_val_t alignment) {
  return AllocateAlignedOrThrow(size, alignment);
}
void* operator new[](size_t size, std::align_val_t alignment) {
  return AllocateAlignedOrThrow(size, alignment);
}
void* operator new(size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return AllocateAligned(size, alignment);
}
void* operator new[](size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return AllocateAligned(size, alignment);
}
void operator delete(void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, std::align_val_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, size_t, std::align_val_t) noexcept { std::free(pointer); }
void operator delete[](void* pointer, size_t, std::align_val_t) noexcept { std::free(pointer); }
void operator delete(void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(pointer);
}
void operator delete[](void* pointer, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(pointer);
}
