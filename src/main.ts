// Entry point of the browser app (index.html).
import './app/ui/style.css';
import { App } from './app/App.ts';

function fail(message: string): void {
  const status = document.getElementById('status-message');
  if (status) {
    status.textContent = message;
    status.className = 'message error';
  }
}

window.addEventListener('error', (e) => fail(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => fail(`Unexpected error: ${(e.reason as Error)?.message ?? String(e.reason)}`));

try {
  const app = new App();
  void app.start();
} catch (error) {
  fail(`Illumination Brush could not start: ${(error as Error).message}`);
}
