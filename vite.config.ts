import { defineConfig } from 'vite';

// The app is served built (npm start) from dist/; workers are ES modules.
export default defineConfig({
  root: '.',
  base: './',
  build: { outDir: 'dist', target: 'es2022', sourcemap: true },
  worker: { format: 'es' },
  server: { host: '127.0.0.1', port: Number(process.env.PORT ?? 5173) },
});
