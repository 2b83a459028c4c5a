// Dropping files anywhere on the page: the viewport shows a hint while files are dragged over.

export function bindFileDrop(hintTarget: HTMLElement, onFiles: (files: File[]) => void): void {
  let depth = 0; // dragenter/dragleave fire for every element crossed
  const clear = () => {
    depth = 0;
    hintTarget.classList.remove('dropping');
  };
  window.addEventListener('dragenter', (e) => {
    if (!e.dataTransfer?.types.includes('Files')) return;
    depth++;
    hintTarget.classList.add('dropping');
  });
  window.addEventListener('dragleave', () => {
    if (--depth <= 0) clear();
  });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    clear();
    onFiles([...(e.dataTransfer?.files ?? [])]);
  });
}
